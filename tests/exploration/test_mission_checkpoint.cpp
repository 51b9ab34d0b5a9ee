// A mission resumed from its checkpoint goes on as the one it was taken from: in the two-room
// world, after the first ring and a few views, a second mission built from the checkpoint (the
// images' clouds, a fresh planner, a simulator placed at the true pose with the same counters)
// proposes what the first proposes next, from the same estimate, with the same grid, and the
// checkpoint it gives is the one it was made from.
#include <gtest/gtest.h>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

MissionParams params_for(const drivers::WorldMesh& world) {
    MissionParams p;
    p.grid.floor_z_m = world.floor_z();
    return p;
}

TEST(MissionCheckpoint, AResumedMissionProposesWhatTheOriginalWould) {
    const drivers::WorldMesh world = testing::two_rooms_with_door();
    const RobotDescription robot;
    drivers::SimulatedRobot sim{world, Pose2{2.0, 2.0, 0.0}, robot};
    NbvPlanner planner;
    Mission mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params_for(world));
    for (int step = 0; step < 4 && !mission.finished(); ++step) mission.execute(mission.propose());
    ASSERT_GE(mission.map().size(), 4u);

    const MissionCheckpoint checkpoint = mission.checkpoint();
    std::vector<SurfelCloud> clouds;
    for (std::size_t i = 0; i < mission.map().size(); ++i) clouds.push_back(mission.map().scan(static_cast<int>(i)).cloud);
    drivers::SimulationConfig config = drivers::simulation_for(robot, 1);
    config.counters = sim.counters();
    drivers::SimulatedRobot sim2{world, sim.true_pose(), robot, config};
    NbvPlanner planner2;
    Mission resumed(sim2.scanner(), sim2.camera(), sim2.base(), robot, planner2, params_for(world), checkpoint, clouds);

    EXPECT_EQ(resumed.map().size(), mission.map().size());
    EXPECT_DOUBLE_EQ(resumed.mission_time_s(), mission.mission_time_s());
    EXPECT_DOUBLE_EQ(resumed.path_length_m(), mission.path_length_m());
    EXPECT_TRUE(resumed.pose().translation().isApprox(mission.pose().translation(), 1e-12));
    EXPECT_EQ(resumed.planner().mode(), mission.planner().mode());
    EXPECT_EQ(resumed.planner().spaces().size(), mission.planner().spaces().size());
    ASSERT_EQ(resumed.grid().cols(), mission.grid().cols());
    ASSERT_EQ(resumed.grid().rows(), mission.grid().rows());
    int differing = 0;
    for (int r = 0; r < mission.grid().rows(); ++r) {
        for (int c = 0; c < mission.grid().cols(); ++c) {
            const GridCell& a = mission.grid().at(c, r);
            const GridCell& b = resumed.grid().at(c, r);
            differing += a.is_ground != b.is_ground || a.is_wall != b.is_wall || a.is_blocked != b.is_blocked ||
                         a.points != b.points;
        }
    }
    EXPECT_EQ(differing, 0);
    ASSERT_EQ(resumed.log().size(), mission.log().size() + 1);
    EXPECT_EQ(resumed.log().back().event, MissionEvent::Resumed);

    const Proposal next = mission.propose();
    const Proposal next2 = resumed.propose();
    EXPECT_EQ(next2.mode, next.mode);
    EXPECT_EQ(next2.kind, next.kind);
    EXPECT_TRUE(next2.goal.translation().isApprox(next.goal.translation(), 1e-9))
        << next2.goal.x_m << ", " << next2.goal.y_m << " against " << next.goal.x_m << ", " << next.goal.y_m;
    EXPECT_NEAR(next2.goal.yaw_rad, next.goal.yaw_rad, 1e-9);

    // The images' records and the graph come back as they went in.
    const MissionCheckpoint again = resumed.checkpoint();
    ASSERT_EQ(again.images.size(), checkpoint.images.size());
    for (std::size_t i = 0; i < again.images.size(); ++i) {
        EXPECT_EQ(again.images[i].name, checkpoint.images[i].name);
        EXPECT_TRUE(again.images[i].T_map_scan.isApprox(checkpoint.images[i].T_map_scan, 1e-12));
        EXPECT_EQ(again.images[i].registered, checkpoint.images[i].registered);
    }
    EXPECT_EQ(again.graph_edges.size(), checkpoint.graph_edges.size());
    EXPECT_EQ(again.constraints.size(), checkpoint.constraints.size());
}

// A checkpoint whose parts do not fit each other is refused, naming what.
TEST(MissionCheckpoint, ACheckpointThatDoesNotFitIsRefused) {
    const drivers::WorldMesh world = testing::two_rooms_with_door();
    const RobotDescription robot;
    drivers::SimulatedRobot sim{world, Pose2{2.0, 2.0, 0.0}, robot};
    NbvPlanner planner;
    MissionCheckpoint c;
    c.images.resize(2);
    c.image_path_m = {0.0, 0.0};
    EXPECT_THROW(Mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params_for(world), c, {}),
                 std::invalid_argument);  // two records, no cloud
    c.image_path_m = {0.0};
    EXPECT_THROW(Mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params_for(world), c,
                         std::vector<SurfelCloud>(2)),
                 std::invalid_argument);  // a path length missing
    c.image_path_m = {0.0, 0.0};
    PoseConstraint edge;
    edge.a = 0, edge.b = 5;
    c.graph_edges = {edge};
    EXPECT_THROW(Mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params_for(world), c,
                         std::vector<SurfelCloud>(2)),
                 std::invalid_argument);  // an edge to an image it does not have
}

}  // namespace
}  // namespace nbv
