#pragma once
// The attributed grid of the built-in building from six simulated images at true poses (the
// corridor and its three rooms), for planning tests and benchmarks.
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/planning/attributed_grid.hpp"
#include "test_worlds.hpp"

namespace nbv::testing {

inline AttributedGrid builtin_building_grid() {
    const drivers::WorldMesh world = drivers::load_world(builtin_world());
    const RobotDescription robot;
    AttributedGrid grid;
    for (const Pose2 pose : {Pose2{2.0, 1.0, 0.0}, Pose2{7.0, 1.0, 0.0}, Pose2{12.0, 1.0, 0.0},
                             Pose2{2.0, 3.3, 0.5}, Pose2{9.0, 4.0, 0.2}, Pose2{6.0, -2.0, -0.4}}) {
        drivers::SimulatedRobot sim(world, pose, robot);
        const ProcessedScan scan =
            process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot);
        grid.add_points(scan.mesh.vertices, pose.to_isometry(world.floor_z()) * robot.T_robot_scanner);
    }
    grid.update_indirect();
    return grid;
}

}  // namespace nbv::testing
