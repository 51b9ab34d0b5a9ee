#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "nbv/engine/math/random.hpp"
#include "sim_state.hpp"

namespace nbv::drivers {

RgbImage SimulatedCamera::capture() {
    const PinholeCamera& cam = s_.robot.camera;
    const SimCameraConfig& cfg = s_.config.camera;
    const Eigen::Isometry3d T_world_camera =
        s_.T_world_robot() * s_.robot.T_robot_scanner * s_.robot.T_scanner_camera;
    const Eigen::Vector3f origin = T_world_camera.translation().cast<float>();
    const Eigen::Matrix3d R = T_world_camera.linear();
    const std::uint64_t frame = s_.frames_taken++;
    RgbImage image{cam.width_px, cam.height_px, {}};
    image.rgb.assign(static_cast<std::size_t>(3) * cam.width_px * cam.height_px, 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, cam.height_px), [&](const tbb::blocked_range<int>& r) {
        for (int y = r.begin(); y != r.end(); ++y) {
            Rng rng(s_.config.seed, stream_id(RandomStream::Camera, frame, y));
            for (int x = 0; x < cam.width_px; ++x) {
                const Eigen::Vector3f dir = (R * cam.ray(x, y)).cast<float>();
                const auto hit = s_.caster.cast(origin, dir, 1000.0f);
                if (!hit) continue;  // nothing there: black
                const float shade = static_cast<float>(
                    cfg.ambient + (1.0 - cfg.ambient) * std::abs(hit->normal.dot(dir)));
                const Eigen::Vector3f color = s_.caster.color(*hit) * shade;
                std::uint8_t* px = image.pixel(x, y);
                for (int k = 0; k < 3; ++k) {
                    const double value = color[k] + rng.normal() * cfg.noise_sigma;
                    px[k] = static_cast<std::uint8_t>(std::clamp(std::lround(value * 255.0), 0L, 255L));
                }
            }
        }
    });
    return image;
}

}  // namespace nbv::drivers
