// A corridor floored with checkerboard tiles (the random-building suite's world 20: 0.5 m tiles,
// walls turned 22 deg from the map's axes, the robot's start), where the geometry holds nothing
// along the corridor: the ring taken at the start, registered from its true poses.
#include <gtest/gtest.h>

#include <cmath>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/drivers/world/world_obj_writer.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/math/angles.hpp"
#include "random_building.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

struct TiledRing {
    std::vector<SurfelCloud> images;             ///< scanner frames
    std::vector<Eigen::Isometry3d> T_map_scan;   ///< true poses
};

const TiledRing& tiled_corridor_ring() {
    static const TiledRing ring = [] {
        // Written and loaded as the suite does (the file is Y up; the floor found under the start).
        const auto dir = testing::temp_dir("tiled_corridor");
        drivers::write_world_obj(dir, "building", assets::make_random_building(assets::make_random_layout(20)));
        drivers::WorldOptions options;
        options.start_xy = Eigen::Vector2d(10.291, 5.31228);
        const drivers::WorldMesh world = drivers::load_world(dir / "building.obj", options);
        const RobotDescription robot;
        TiledRing out;
        for (int k = 0; k < 3; ++k) {
            const Pose2 pose{10.291, 5.31228, deg_to_rad(22.0128 + 120.0 * k)};
            drivers::SimulationConfig config;
            config.seed = 1 + static_cast<std::uint64_t>(k);
            drivers::SimulatedRobot sim(world, pose, robot, config);
            out.images.push_back(surfels_from_mesh(
                process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot,
                                    MissionParams{}.acquisition).mesh));
            out.T_map_scan.push_back(pose.to_isometry() * robot.T_robot_scanner);
        }
        return out;
    }();
    return ring;
}

// The bound of a turn in place by 120 deg, about as the mission sets it.
CorrectionLimit turn_in_place_limit() {
    CorrectionLimit limit{0.15, 0.05 + 0.04 * deg_to_rad(120.0), deg_to_rad(0.5)};
    limit.planar_covariance = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, std::pow(deg_to_rad(2.0), 2)).asDiagonal();
    limit.max_planar_sigmas = 4.0;
    return limit;
}

// Among the results from the heading hypotheses, the one with the most support at the data's
// own noise is taken. By the share of surfels paired within two voxels (10 cm), a start 3 deg
// off converged 2.6 deg off (rms 2.6 cm) and was as well supported (0.30) as the true pose's
// (rms 0.4 cm, 0.29) and was taken. Geometry only: with the remission term this corridor's
// second image does not converge from its true pose (see the closing note of 2026-12-21).
TEST(TiledCorridor, AmongStartsTheResultAtTheDatasNoiseIsTaken) {
    const TiledRing& ring = tiled_corridor_ring();
    ScanMapParams params = MissionParams{}.map;
    params.icp.lambda_remission_m2 = 0.0;
    params.icp.remission_residual_weight = params.icp.finest_remission_residual_weight = 0.0;
    ScanMap map(params);
    map.add_scan("scan000", ring.images[0], ring.T_map_scan[0]);
    for (int k = 1; k < 3; ++k) {
        SCOPED_TRACE("image " + std::to_string(k));
        const MappedScan& s = map.scan(map.add_scan("scan00" + std::to_string(k), ring.images[k], ring.T_map_scan[k],
                                                    turn_in_place_limit()));
        ASSERT_TRUE(s.registered) << s.failure;
        const Eigen::Isometry3d e = ring.T_map_scan[k].inverse() * s.T_map_scan;
        EXPECT_LT(e.translation().norm(), 0.01);
        EXPECT_LT(rad_to_deg(Eigen::AngleAxisd(e.linear()).angle()), 0.1);
    }
}

}  // namespace
}  // namespace nbv
