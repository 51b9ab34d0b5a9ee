#include "freiburg_corridor.hpp"

#include <vector>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/math/angles.hpp"
#include "test_worlds.hpp"

namespace nbv::testing {

namespace {

/// The images at `model_places` merged (5 cm) and the image at `corridor` (robot poses).
CorridorScene simulate_scene(const std::vector<Pose2>& model_places, const Pose2& corridor) {
    drivers::WorldOptions options;
    options.add_floor = true;
    options.ceiling_m = 2.6;
    const drivers::WorldMesh world = drivers::load_world(shared_data_dir() / "worlds" / "Freiburg52.dae", options);
    const RobotDescription robot;
    std::uint64_t seed = 1;
    const auto image_at = [&](const Pose2& pose) {
        drivers::SimulationConfig config;
        config.seed = seed++;
        drivers::SimulatedRobot sim(world, pose, robot, config);
        // Processed as the mission processes its images.
        return surfels_from_mesh(process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot,
                                                     MissionParams{}.acquisition).mesh);
    };
    const auto scanner_pose = [&](const Pose2& pose) { return pose.to_isometry() * robot.T_robot_scanner; };
    SurfelCloud all;
    for (const Pose2& place : model_places) all.append(image_at(place), scanner_pose(place));
    CorridorScene out;
    out.model = voxel_downsample(all, 0.05);
    out.source = image_at(corridor);
    out.T_map_source = scanner_pose(corridor);
    return out;
}

}  // namespace

const CorridorScene& freiburg_corridor_scene() {
    static const CorridorScene scene = simulate_scene(
        {{3.0, 7.0, 0.0},
         {3.0, 7.0, deg_to_rad(120.0)},
         {3.0, 7.0, deg_to_rad(-117.6)},
         {1.03, 5.73, deg_to_rad(-145.0)},
         {0.43, 5.88, deg_to_rad(-130.0)},
         {1.02, 3.92, deg_to_rad(90.0)},
         {1.02, 3.92, deg_to_rad(-149.0)},
         {1.02, 3.92, deg_to_rad(-28.0)}},
        {5.02, 4.17, deg_to_rad(-11.0)});
    return scene;
}

const CorridorScene& freiburg_corridor_scene_facing_north_east() {
    static const CorridorScene scene = simulate_scene(
        {{1.662, 3.828, deg_to_rad(-69.7)},
         {3.0, 7.0, deg_to_rad(120.0)},
         {3.0, 7.0, deg_to_rad(-117.9)},
         {3.0, 7.0, 0.0},
         {1.02, 3.922, deg_to_rad(-145.4)},
         {1.02, 3.922, deg_to_rad(90.0)}},
        {6.112, 3.75, deg_to_rad(65.3)});
    return scene;
}

}  // namespace nbv::testing
