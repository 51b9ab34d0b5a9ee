// What an operator may ask of a mission: a view of their own (checked: inside the grid, on
// explored ground, clear for the footprint, reachable) and the refusal of a door transition
// (never proposed again), in the two-room test world.
#include <gtest/gtest.h>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

struct TwoRooms {
    drivers::WorldMesh world = testing::two_rooms_with_door();
    RobotDescription robot;
    drivers::SimulatedRobot sim{world, Pose2{2.0, 2.0, 0.0}, robot};
    NbvPlanner planner;
    Mission mission{sim.scanner(), sim.camera(), sim.base(), robot, planner, [&] {
                        MissionParams p;
                        p.grid.floor_z_m = world.floor_z();
                        return p;
                    }()};
    /// Proposes and executes until a proposal of `kind` comes (returned, not executed).
    std::optional<Proposal> run_until(Proposal::Kind kind, int max_steps = 20) {
        for (int k = 0; k < max_steps && !mission.finished(); ++k) {
            Proposal p = mission.propose();
            if (p.kind == kind) return p;
            mission.execute(p);
        }
        return std::nullopt;
    }
};

TEST(MissionOperator, AnOverrideIsCheckedAgainstTheGrid) {
    TwoRooms t;
    t.mission.execute(t.mission.propose());  // MakeFirstScan's image
    t.mission.execute(t.mission.propose());  // the rest of the ring
    ASSERT_GE(t.mission.map().size(), 3u);
    std::string why;
    EXPECT_FALSE(t.mission.override_view({50.0, 2.0, 0.0}, why));
    EXPECT_EQ(why, "the goal is outside the grid");
    EXPECT_FALSE(t.mission.override_view({0.02, 2.0, 0.0}, why));  // the west wall
    EXPECT_TRUE(why == "the goal lies on a wall" || why.find("obstacle") != std::string::npos) << why;
    EXPECT_FALSE(t.mission.override_view({2.0, 0.3, 0.0}, why));  // 0.3 m from the south wall
    EXPECT_NE(why.find("near an obstacle"), std::string::npos) << why;

    const std::optional<Proposal> view = t.mission.override_view({3.5, 1.2, M_PI / 2}, why);
    ASSERT_TRUE(view) << why;
    EXPECT_EQ(view->kind, Proposal::Kind::Scan);
    EXPECT_EQ(view->reason, "operator's view");
    ASSERT_EQ(view->scan_yaws_rad.size(), 1u);
    EXPECT_DOUBLE_EQ(view->scan_yaws_rad[0], M_PI / 2);
    EXPECT_TRUE(view->waypoints.back().isApprox(Eigen::Vector2d(3.5, 1.2)));
    const Outcome o = t.mission.execute(*view);
    EXPECT_TRUE(o.completed) << o.failure;
    EXPECT_NEAR(t.sim.true_pose().x_m, 3.5, 0.1);
    EXPECT_NEAR(t.sim.true_pose().y_m, 1.2, 0.1);
}

TEST(MissionOperator, ARefusedDoorIsNotProposedAgain) {
    TwoRooms t;
    const std::optional<Proposal> door = t.run_until(Proposal::Kind::CrossDoor);
    ASSERT_TRUE(door) << "no door transition proposed";
    std::string why;
    EXPECT_FALSE(t.mission.refuse_door(door->door + 7, why));
    EXPECT_NE(why.find("no door"), std::string::npos);
    ASSERT_TRUE(t.mission.refuse_door(door->door, why)) << why;
    EXPECT_TRUE(t.planner.doors().doors()[door->door].refused);
    EXPECT_EQ(t.mission.log().back().event, "operator");
    // The one door refused, the first room explored: nothing else is worth doing.
    for (int k = 0; k < 20 && !t.mission.finished(); ++k) {
        const Proposal p = t.mission.propose();
        EXPECT_NE(p.kind, Proposal::Kind::CrossDoor) << p.reason;
        t.mission.execute(p);
    }
    EXPECT_TRUE(t.mission.finished());
    EXPECT_LT(t.sim.true_pose().x_m, 5.0) << "the robot stayed in the first room";
}

}  // namespace
}  // namespace nbv
