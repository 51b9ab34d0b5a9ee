#pragma once
// A simulated RoSi on pseudo-terminals for tests: a SimulatedLms200 whose lines are cast into a
// world at a SimulatedRotationUnit's true angle of each value, through a true mount, as the real
// devices would send them (drivers_tests, station_tests).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <vector>

#include "nbv/drivers/lms/rosi_scanner.hpp"
#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/drivers/sim/simulated_lms200.hpp"
#include "nbv/drivers/sim/simulated_rotation_unit.hpp"

namespace nbv::testing {

using drivers::RayCaster;
using drivers::RosiScannerConfig;
using drivers::SimRotationUnitConfig;
using drivers::SimulatedLms200;
using drivers::SimulatedRotationUnit;
using drivers::WorldMesh;

/// The devices on their ptys, casting into `world` from the scanner at T_world_scanner with the
/// true `mount`; every line's values and true axis angles kept for the figures.
struct PtyRosi {
    const WorldMesh& world;
    RayCaster caster;
    Eigen::Isometry3d T_world_scanner;
    /// Where set, where the scanner stands when a line is cast (a robot that moves), instead of
    /// T_world_scanner.
    std::function<Eigen::Isometry3d()> follow;
    RosiMount mount;
    int resolution_cdeg;
    SimulatedRotationUnit unit;
    std::mutex mutex;
    std::map<std::vector<std::uint16_t>, std::vector<double>> truth;  ///< a line's values -> its true angles
    std::vector<std::uint8_t> last_remission;  ///< the last line cast's, for its 0xC4 reply
    std::unique_ptr<SimulatedLms200> lms;

    PtyRosi(const WorldMesh& w, const Eigen::Isometry3d& T, RosiMount m, int res_cdeg, SimRotationUnitConfig unit_config)
        : world(w), caster(w), T_world_scanner(T), mount(m), resolution_cdeg(res_cdeg), unit(unit_config) {
        const int passes = 100 / res_cdeg;
        lms = std::make_unique<SimulatedLms200>(
            SimulatedLms200::TimedScan([this](int, std::chrono::steady_clock::time_point end) { return cast(end); }), 9600, passes / 75.0);
        lms->pace_lines(true);
        // Remission as the simulator gives it, 0-255 (the unit then behaves as an LMS 291-S14).
        lms->set_reflectivity([this](int) {
            const std::lock_guard<std::mutex> lock(mutex);
            return last_remission;
        });
    }

    /// A line whose sweep ends at `end`: value j in pass j mod passes of the mirror at 75 Hz.
    std::vector<std::uint16_t> cast(std::chrono::steady_clock::time_point end) {
        const int n = 180 * 100 / resolution_cdeg + 1, passes = 100 / resolution_cdeg;
        const double step = resolution_cdeg / 100.0 * std::numbers::pi / 180.0, turn_s = 1.0 / 75.0;
        std::vector<std::uint16_t> mm(n);
        std::vector<std::uint8_t> remission(n, 0);
        std::vector<double> angles(n);
        const Eigen::Isometry3d T_world = follow ? follow() : T_world_scanner;
        for (int j = 0; j < n; ++j) {
            const double t = (passes - 1 - j % passes) * turn_s + (std::numbers::pi - j * step) / (2 * std::numbers::pi) * turn_s;
            angles[j] = unit.true_angle_rad(end - std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t)));
            const Eigen::Vector3d o = mounted_point(mount, j * step, angles[j], 0.0);
            const Eigen::Vector3d d = (mounted_point(mount, j * step, angles[j], 1.0) - o).normalized();
            const auto hit = caster.cast((T_world * o).cast<float>(), (T_world.linear() * d).cast<float>(), 8.0f);
            mm[j] = hit ? static_cast<std::uint16_t>(std::lround(hit->distance_m * 1000.0)) : 0x1FFF;
            if (hit) remission[j] = static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(caster.remission(*hit), 0.0f, 1.0f)));
        }
        const std::lock_guard<std::mutex> lock(mutex);
        last_remission = remission;
        truth[mm] = std::move(angles);
        return mm;
    }

    /// The world's first surface from the scanner's origin along a cell's angles.
    std::optional<drivers::RayHit> hit_along(double alpha, double beta) const {
        const Eigen::Vector3d d = T_world_scanner.linear() * rosi_direction(alpha, beta);
        return caster.cast(T_world_scanner.translation().cast<float>(), d.cast<float>(), 8.5f);
    }
    /// The range the world shows along a cell's angles (nullopt: none).
    std::optional<double> direct(double alpha, double beta) const {
        const auto hit = hit_along(alpha, beta);
        return hit ? std::optional<double>(hit->distance_m) : std::nullopt;
    }

    /// Of an image's valid cells, how many lie within tolerance_m of the world along their angles.
    int within(const DepthImage& image, double tolerance_m, int* valid = nullptr) const {
        int n = 0, v = 0;
        for (int i = 0; i < image.size(); ++i) {
            if (!image.valid(i)) continue;
            ++v;
            const std::optional<double> d = direct(image.alpha_rad[i], image.beta_rad[i]);
            n += d && std::abs(*d - image.range_m[i]) < tolerance_m;
        }
        if (valid) *valid = v;
        return n;
    }

    /// The world's remission along a cell's angles (nullopt: nothing there).
    std::optional<float> direct_remission(double alpha, double beta) const {
        const auto hit = hit_along(alpha, beta);
        return hit ? std::optional<float>(caster.remission(*hit)) : std::nullopt;
    }

    RosiScannerConfig config(int res_cdeg, double beta_step_rad) const {
        RosiScannerConfig c;
        c.lms.port = lms->line_path();
        c.lms.baud = 500000;
        c.lms.resolution_cdeg = res_cdeg;
        c.unit.port = unit.line_path();
        c.beta_step_rad = beta_step_rad;
        c.mount = mount;  // as a calibration found it
        c.image_timeout_s = 20.0;
        return c;
    }
};

}  // namespace nbv::testing
