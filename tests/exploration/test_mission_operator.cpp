// What an operator may ask of a mission: a view of their own (checked: inside the grid, on
// explored ground, clear for the footprint, reachable) and the refusal of a door transition
// (never proposed again), in the two-room test world.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

struct TwoRooms {
    explicit TwoRooms(const std::function<void(MissionParams&)>& adjust = {})
        : mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, [&] {
              MissionParams p;
              p.grid.floor_z_m = world.floor_z();
              if (adjust) adjust(p);
              return p;
          }()) {}
    drivers::WorldMesh world = testing::two_rooms_with_door();
    RobotDescription robot;
    drivers::SimulatedRobot sim{world, Pose2{2.0, 2.0, 0.0}, robot};
    NbvPlanner planner;
    Mission mission;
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

TEST(MissionOperator, ARefusedMotionLeavesABumpInTheGrid) {
    // A path straight into the west wall (as a grid that missed it would plan): the base drives
    // until its footprint would touch the wall and stops; the mission counts the way it went
    // and marks the spot ahead as a low obstacle.
    TwoRooms t;
    t.mission.execute(t.mission.propose());
    const double path_before = t.mission.path_length_m();
    Proposal into_wall;
    into_wall.kind = Proposal::Kind::Scan;
    into_wall.goal = {0.1, 2.0, M_PI};
    into_wall.waypoints = {{2.0, 2.0}, {0.1, 2.0}};
    const Outcome o = t.mission.execute(into_wall);
    EXPECT_FALSE(o.completed);
    EXPECT_NE(o.failure.find("would hit an obstacle"), std::string::npos) << o.failure;
    // Up to the contact, and the 5 cm backed off from it.
    EXPECT_NEAR(t.mission.path_length_m() - path_before, 2.0 - t.sim.true_pose().x_m + 2 * 0.05, 0.05);
    const auto is_bump = [](const LogEntry& e) { return e.event == MissionEvent::Bump; };
    EXPECT_EQ(std::count_if(t.mission.log().begin(), t.mission.log().end(), is_bump), 1);
    const auto bump = std::find_if(t.mission.log().begin(), t.mission.log().end(), is_bump);
    // The base stopped the centre its radius short of the wall; the bump lies half a cell short
    // of the wall, within the estimate's few centimetres (the relocalising image, facing the wall
    // from so close, may not register: then within the odometry's few degrees).
    bool bumped_near_wall = false;
    const AttributedGrid& g = t.mission.grid();
    for (double x = -0.05; x <= 0.15; x += 0.025) {
        for (double y = 1.9; y <= 2.1; y += 0.025) {
            const auto c = g.cell_of({x, y});
            bumped_near_wall |= c && g.at(c->x(), c->y()).bumped;
        }
    }
    EXPECT_TRUE(bumped_near_wall) << bump->text;
    // The base stopped where the footprint touched (its radius from the wall), then the mission
    // backed off 5 cm, straight away from the contact.
    EXPECT_NEAR(t.sim.true_pose().x_m, t.robot.footprint_radius_m + 0.05, 0.02) << "stops where the footprint touches, backs off";
    EXPECT_EQ(std::count_if(t.mission.log().begin(), t.mission.log().end(),
                            [](const LogEntry& e) { return e.event == MissionEvent::BackOff; }), 1);
}

TEST(MissionOperator, ALongDriveStopsForAnImageWhereTheHeadingWouldDriftTooFar) {
    // 1 deg of heading sigma allowed, 1 deg per metre of drift: a 2.4 m drive stops after 1 m
    // for an image (registered, so the bound starts again) and drives the rest (1.4 m, less
    // than the next 1 m plus the 0.5 m a stop must leave) from there.
    drivers::WorldMesh world = testing::two_rooms_with_door();
    RobotDescription robot;
    drivers::SimulatedRobot sim{world, Pose2{2.0, 2.0, 0.0}, robot};
    NbvPlanner planner;
    MissionParams params;
    params.grid.floor_z_m = world.floor_z();
    params.localizer.relocalise_heading_sigma_rad = deg_to_rad(1.0);
    params.localizer.relocalise_min_step_m = 0.5;
    Mission mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params);
    mission.execute(mission.propose());
    const std::size_t images_before = mission.map().size();
    Proposal view;
    view.kind = Proposal::Kind::Scan;
    view.goal = {4.4, 2.0, 0.0};
    view.scan_yaws_rad = {0.0};
    view.waypoints = {{2.0, 2.0}, {4.4, 2.0}};
    const Outcome o = mission.execute(view);
    EXPECT_TRUE(o.completed) << o.failure;
    EXPECT_EQ(o.images.size(), 1u) << "the stop's image is the mission's, not the view's";
    ASSERT_EQ(mission.map().size(), images_before + 2);
    const auto stop = std::find_if(mission.log().begin(), mission.log().end(),
                                   [](const LogEntry& e) { return e.event == MissionEvent::Relocalise; });
    ASSERT_NE(stop, mission.log().end());
    EXPECT_NE(stop->text.find("after 1.00 m of a 2.40 m drive"), std::string::npos) << stop->text;
    EXPECT_TRUE(mission.map().scan(static_cast<int>(images_before)).registered);
    EXPECT_NEAR(sim.true_pose().x_m, 4.4, 0.1);
    EXPECT_NEAR(sim.true_pose().y_m, 2.0, 0.1);
}

TEST(MissionOperator, ADoorIsCrossedFromAnImageWhereThePositionGrewUncertain) {
    // With a bound below any drive's uncertainty, the crossing stops at its approach point for
    // an image (registered: the door's leg starts from it); with the bound off, no such image.
    for (const double bound : {0.001, 0.0}) {
        TwoRooms t([&](MissionParams& p) { p.localizer.door_position_sigma_m = bound; });
        const std::optional<Proposal> door = t.run_until(Proposal::Kind::CrossDoor);
        ASSERT_TRUE(door) << "no door transition proposed";
        const std::size_t images = t.mission.map().size();
        const Outcome o = t.mission.execute(*door);
        EXPECT_TRUE(o.completed) << o.failure;
        const auto stop = std::find_if(t.mission.log().begin(), t.mission.log().end(), [](const LogEntry& e) {
            return e.event == MissionEvent::Relocalise && e.text.find("before the door") != std::string::npos;
        });
        if (bound > 0) {
            ASSERT_NE(stop, t.mission.log().end());
            EXPECT_EQ(t.mission.map().size(), images + 1 + o.images.size());
            EXPECT_TRUE(t.mission.map().scan(static_cast<int>(images)).registered);
        } else {
            EXPECT_EQ(stop, t.mission.log().end()) << stop->text;
            EXPECT_EQ(t.mission.map().size(), images + o.images.size());
        }
        EXPECT_GT(t.sim.true_pose().x_m, 5.1) << "through the door";
    }
}

TEST(MissionOperator, BadContactTiltAndStopParametersAreRefused) {
    TwoRooms t;
    const auto refused = [&](const char* name, const std::function<void(MissionParams&)>& set) {
        MissionParams params;
        set(params);
        try {
            Mission mission(t.sim.scanner(), t.sim.camera(), t.sim.base(), t.robot, t.planner, params);
            ADD_FAILURE() << name << " was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    };
    refused("bump_reach_m", [](MissionParams& p) { p.bump_reach_m = -0.1; });
    refused("back_off_m", [](MissionParams& p) { p.back_off_m = -0.05; });
    refused("max_tilt_rad", [](MissionParams& p) { p.localizer.max_tilt_rad = 0.0; });
    refused("relocalise_min_step_m", [](MissionParams& p) { p.localizer.relocalise_min_step_m = 0.0; });
    refused("door_position_sigma_m", [](MissionParams& p) { p.localizer.door_position_sigma_m = -0.01; });
    refused("correction_max_planar_sigmas", [](MissionParams& p) { p.localizer.correction_max_planar_sigmas = -1.0; });
    refused("look_back_min_drive_m", [](MissionParams& p) { p.look_back_min_drive_m = -1.0; });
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
    EXPECT_EQ(t.mission.log().back().event, MissionEvent::Operator);
    // The one door refused, the first room explored: nothing else is worth doing.
    for (int k = 0; k < 20 && !t.mission.finished(); ++k) {
        const Proposal p = t.mission.propose();
        EXPECT_NE(p.kind, Proposal::Kind::CrossDoor) << p.reason;
        t.mission.execute(p);
    }
    EXPECT_TRUE(t.mission.finished());
    EXPECT_LT(t.sim.true_pose().x_m, 5.0) << "the robot stayed in the first room";
}


// Limits end a mission and say which: none on images by default, the mission time as the
// safety limit.
TEST(MissionLimits, EachLimitEndsTheMissionAndIsNamed) {
    EXPECT_EQ(MissionParams{}.max_scans, 0);  // no silent image cap
    TwoRooms images([](MissionParams& p) { p.max_scans = 2; });
    images.mission.run();
    EXPECT_EQ(images.mission.end(), MissionEnd::ImageLimit);
    EXPECT_EQ(images.mission.map().size(), 2u);
    EXPECT_EQ(images.mission.end_reason(), "the image limit (2) is reached");

    TwoRooms time([](MissionParams& p) { p.max_mission_time_s = 1.0; });
    time.mission.run();
    EXPECT_EQ(time.mission.end(), MissionEnd::TimeLimit);
    EXPECT_EQ(std::string(to_string(time.mission.end())), "time_limit");
    EXPECT_GE(time.mission.mission_time_s(), 1.0);
    EXPECT_NE(time.mission.end_reason().find("mission time limit"), std::string::npos) << time.mission.end_reason();

    TwoRooms stopped;
    stopped.mission.stop("stopped by the operator");
    EXPECT_EQ(stopped.mission.end(), MissionEnd::Stopped);
    EXPECT_FALSE(stopped.mission.stop_at_limit());  // ended already
    EXPECT_THROW(TwoRooms([](MissionParams& p) { p.max_scans = -1; }), std::invalid_argument);
    EXPECT_THROW(TwoRooms([](MissionParams& p) { p.max_mission_time_s = 0.0; }), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
