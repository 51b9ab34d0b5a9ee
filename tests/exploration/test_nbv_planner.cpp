// The paper's strategy step by step on synthetic floor plans: the first image and the ring, room
// or floor from the unreflected share, the door crossed through its middle, Finished only when
// no door is left, goals given up after repeated failures, a stop's second image facing back
// where that half gains too, and no view's gain behind a door not crossed yet.
#include <gtest/gtest.h>

#include <cmath>

#include "nbv/engine/exploration/frontier_planner.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "nbv/engine/exploration/remaining_unknown.hpp"
#include "synthetic_grids.hpp"

namespace nbv {
namespace {

Outcome done(std::vector<int> images, double unreflected, const Pose2& at) {
    Outcome o;
    o.completed = true;
    o.images = std::move(images);
    o.unreflected_share.assign(o.images.size(), unreflected);
    o.pose = at;
    return o;
}

/// Runs MakeFirstScan and FastRoomScan at `at` with the given unreflected share.
void first_ring(NbvPlanner& planner, const AttributedGrid& grid, const Pose2& at, double unreflected) {
    const Proposal first = planner.propose(grid, at);
    ASSERT_EQ(first.mode, ExplorationMode::MakeFirstScan);
    ASSERT_EQ(first.scan_yaws_rad.size(), 1u);
    planner.report(first, done({0}, unreflected, at));
    const Proposal ring = planner.propose(grid, at);
    ASSERT_EQ(ring.mode, ExplorationMode::FastRoomScan);
    ASSERT_EQ(ring.scan_yaws_rad.size(), 2u);
    EXPECT_EQ(ring.loop_from_image, 0);
    EXPECT_NEAR(std::abs(wrap_angle(ring.scan_yaws_rad[0] - at.yaw_rad)), 2 * M_PI / 3, 1e-9);
    EXPECT_NEAR(std::abs(wrap_angle(ring.scan_yaws_rad[1] - at.yaw_rad)), 2 * M_PI / 3, 1e-9);
    planner.report(ring, done({1, 2}, unreflected, at));
}

/// A room x 0-6, y 0-4 whose east wall has a 1 m gap (y 1.5-2.5) to nothing: no image ever sees
/// anything through it.
std::vector<Eigen::Vector3f> room_with_gap_points() {
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 6.0f, 0.0f, 4.0f);
    testing::add_wall(points, 0.0f, 6.0f, 0.0f, 0.04f);
    testing::add_wall(points, 0.0f, 6.0f, 3.96f, 4.0f);
    testing::add_wall(points, 0.0f, 0.04f, 0.0f, 4.0f);
    testing::add_wall(points, 5.96f, 6.0f, 0.0f, 1.5f);
    testing::add_wall(points, 5.96f, 6.0f, 2.5f, 4.0f);
    return points;
}

TEST(NbvPlanner, AStopTakesASecondImageFacingBackWhereThatHalfGainsToo) {
    // A strip x 2-6 of a corridor x 0-8 (walls along y = 0 and y = 3 known end to end) is
    // explored: unknown floor lies 2 m ahead and 2 m behind every view in it.
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 2.0f, 6.0f, 0.0f, 3.0f);
    testing::add_wall(points, 0.0f, 8.0f, 0.0f, 0.04f);
    testing::add_wall(points, 0.0f, 8.0f, 2.96f, 3.0f);
    const AttributedGrid grid = testing::grid_of(points, GridConfig{});
    const NbvPlanner planner;
    const PathPlanner paths(grid, planner.params().path);
    std::string why;
    const auto view = planner.best_view(grid, paths, {4.0, 1.5, 0.0}, planner.params().room_rating, why);
    ASSERT_TRUE(view) << why;
    ASSERT_EQ(view->scan_yaws_rad.size(), 2u) << view->reason;
    EXPECT_NEAR(std::abs(wrap_angle(view->scan_yaws_rad[1] - view->scan_yaws_rad[0])), M_PI, 1e-6);
    EXPECT_NE(view->reason.find("facing back"), std::string::npos) << view->reason;

    // Where the unknown lies on one side (a gap in a closed room's east wall), one image facing
    // it is all the stop needs.
    const AttributedGrid gap_grid = testing::grid_of(room_with_gap_points(), GridConfig{});
    const PathPlanner gap_paths(gap_grid, planner.params().path);
    const auto one = planner.best_view(gap_grid, gap_paths, {3.0, 2.0, 0.0}, planner.params().room_rating, why);
    ASSERT_TRUE(one) << why;
    EXPECT_EQ(one->scan_yaws_rad.size(), 1u) << one->reason;
    const Eigen::Vector2d to_gap = Eigen::Vector2d(6.0, 2.0) - one->goal.translation();
    EXPECT_LT(std::abs(wrap_angle(one->scan_yaws_rad[0] - std::atan2(to_gap.y(), to_gap.x()))), M_PI / 2)
        << "it should face the gap: " << one->reason;
}

TEST(NbvPlanner, TheRingDecidesRoomOrFloorByTheUnreflectedShare) {
    const AttributedGrid grid = testing::rooms_with_opening(0.9f, true);
    NbvPlanner room;
    first_ring(room, grid, {2.0, 2.0, 0.0}, 0.0);
    ASSERT_EQ(room.spaces().size(), 1u);
    EXPECT_EQ(room.spaces()[0].kind, SpaceKind::Room);
    EXPECT_EQ(room.mode(), ExplorationMode::ExploreRoom);
    NbvPlanner floor;
    first_ring(floor, grid, {2.0, 2.0, 0.0}, 0.01);
    EXPECT_EQ(floor.spaces()[0].kind, SpaceKind::Floor);
    EXPECT_EQ(floor.mode(), ExplorationMode::ExploreFloor);
}

TEST(NbvPlanner, CrossesTheDoorThroughItsMiddleAndFinishesWhenNoDoorIsLeft) {
    const AttributedGrid grid = testing::rooms_with_opening(0.9f, true);  // the door: y 1.55-2.45
    NbvPlanner planner;
    const Pose2 start{2.0, 2.0, 0.0};
    first_ring(planner, grid, start, 0.0);
    // Everything is known: no view is worth taking, so the door is next.
    const Proposal cross = planner.propose(grid, start);
    ASSERT_EQ(cross.kind, Proposal::Kind::CrossDoor) << cross.reason;
    EXPECT_TRUE(planner.spaces()[0].done);
    ASSERT_GE(cross.waypoints.size(), 3u);
    const Eigen::Vector2d a = cross.waypoints[cross.waypoints.size() - 2], b = cross.waypoints.back();
    EXPECT_LT(a.x(), 4.0);
    EXPECT_GT(b.x(), 4.6);  // the robot's radius and a margin past the wall
    // Straight through the middle of the opening.
    EXPECT_NEAR(a.y(), 2.0, 0.05);
    EXPECT_NEAR(b.y(), 2.0, 0.05);
    const Pose2 beyond{b.x(), b.y(), 0.0};
    planner.report(cross, done({}, 0.0, beyond));
    EXPECT_TRUE(planner.doors().doors().at(cross.door).used);
    EXPECT_EQ(planner.mode(), ExplorationMode::FastRoomScan);
    const Proposal ring = planner.propose(grid, beyond);
    EXPECT_EQ(ring.scan_yaws_rad.size(), 3u);
    planner.report(ring, done({3, 4, 5}, 0.0, beyond));
    const Proposal last = planner.propose(grid, beyond);
    EXPECT_EQ(last.kind, Proposal::Kind::Finish) << last.reason;
    EXPECT_EQ(planner.mode(), ExplorationMode::Finished);
    EXPECT_EQ(planner.spaces().size(), 2u);
}

TEST(NbvPlanner, AStopIsChosenForWhatItAddsNotForTheWallsItSees) {
    // A hall 8 x 4 m, known but for a small patch of floor near the robot (x 1.6-1.9, y 3.2-3.5)
    // and what lies beyond its open east end (3 m open, y 0.5-3.5). A view beside the patch sees
    // every wall and a little unknown; one 5 m on sees much unknown through the open end. Rated
    // by G (w_h 0.3 of every wall beam) the near one won; by what it adds the far one.
    std::vector<Eigen::Vector3f> floor, points;
    testing::add_floor(floor, 0.0f, 8.0f, 0.0f, 4.0f);
    for (const Eigen::Vector3f& p : floor) {
        if (!(p.x() > 1.6f && p.x() < 1.9f && p.y() > 3.2f && p.y() < 3.5f)) points.push_back(p);
    }
    testing::add_wall(points, 0.0f, 8.0f, 0.0f, 0.04f);
    testing::add_wall(points, 0.0f, 8.0f, 3.96f, 4.0f);
    testing::add_wall(points, 0.0f, 0.04f, 0.0f, 4.0f);
    testing::add_wall(points, 7.96f, 8.0f, 0.0f, 0.5f);
    testing::add_wall(points, 7.96f, 8.0f, 3.5f, 4.0f);
    const AttributedGrid grid = testing::grid_of(points);
    NbvPlanner planner;
    const Pose2 start{1.5, 2.0, 0.0};
    first_ring(planner, grid, start, 0.0);
    const Proposal view = planner.propose(grid, start);
    ASSERT_EQ(view.kind, Proposal::Kind::Scan) << view.reason;
    EXPECT_GT(view.goal.x_m, 4.0) << view.reason;
    EXPECT_GT(view.view.gain, 100.0) << view.reason;
}

TEST(NbvPlanner, WhatLiesBehindADoorNotCrossedYetIsNoViewsGain) {
    // The left room is known, the right one only 1.2 m past its 0.9 m door (as a ring sees it
    // through the door): a view beside the door would look through it into the unknown, but
    // that is the other space's, seen from inside it after the crossing. The room is done and
    // the door is next.
    std::vector<Eigen::Vector3f> points;
    for (const Eigen::Vector3f& p : testing::rooms_with_opening_points(0.9f, true)) {
        if (p.x() < 5.2f) points.push_back(p);
    }
    const AttributedGrid grid = testing::grid_of(points);
    NbvPlanner planner;
    const Pose2 start{2.0, 2.0, 0.0};
    first_ring(planner, grid, start, 0.0);
    const Proposal next = planner.propose(grid, start);
    EXPECT_EQ(next.kind, Proposal::Kind::CrossDoor) << next.reason;
    EXPECT_TRUE(planner.spaces()[0].done);
    EXPECT_NE(planner.spaces()[0].done_reason.find("no view worth taking"), std::string::npos)
        << planner.spaces()[0].done_reason;
}

TEST(NbvPlanner, ADoorNarrowerThanTheFootprintIsReportedTooNarrowWithItsWidth) {
    // A 0.7 m door for the 0.8 m robot: Finished, and the reason says why the door was left.
    const AttributedGrid grid = testing::rooms_with_opening(0.7f, true);
    NbvPlanner planner;
    const Pose2 start{2.0, 2.0, 0.0};
    first_ring(planner, grid, start, 0.0);
    const Proposal last = planner.propose(grid, start);
    ASSERT_EQ(last.kind, Proposal::Kind::Finish) << last.reason;
    const std::string said = "door 0: too narrow: ";
    const std::size_t at = last.reason.find(said);
    ASSERT_NE(at, std::string::npos) << last.reason;
    EXPECT_NEAR(std::stod(last.reason.substr(at + said.size())), 0.7, 0.05) << last.reason;  // the measured width
    EXPECT_NE(last.reason.find(" m between the jambs, the footprint is 0.80 m across"), std::string::npos) << last.reason;
}

TEST(NbvPlanner, AViewIntoTheUnknownIsWorthTakingAndReachable) {
    // Only the left room is known: views near the opening see into the unknown right one.
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 4.0f, 0.0f, 4.0f);
    testing::add_wall(points, 0.0f, 4.0f, 0.0f, 0.04f);
    testing::add_wall(points, 0.0f, 4.0f, 3.96f, 4.0f);
    testing::add_wall(points, 0.0f, 0.04f, 0.0f, 4.0f);
    testing::add_wall(points, 3.98f, 4.02f, 0.0f, 1.0f);
    testing::add_wall(points, 3.98f, 4.02f, 3.0f, 4.0f);
    AttributedGrid grid;
    grid.add_points(points);
    grid.update_indirect();
    NbvPlanner planner;
    const Pose2 start{1.0, 2.0, 0.0};
    first_ring(planner, grid, start, 0.0);
    const Proposal view = planner.propose(grid, start);
    ASSERT_EQ(view.kind, Proposal::Kind::Scan) << view.reason;
    EXPECT_EQ(view.mode, ExplorationMode::ExploreRoom);
    EXPECT_GT(view.view.unknown_hits, 0);
    EXPECT_GE(view.view.gain, planner.params().min_gain_share * view.view.window_beams);
    // Facing the opening (east), from inside the known room, with a path to it.
    EXPECT_LT(std::abs(wrap_angle(view.goal.yaw_rad)), M_PI / 2);
    EXPECT_LT(view.goal.x_m, 4.0);
    EXPECT_GT(view.path_length_m, 0.0);
    EXPECT_NEAR((view.waypoints.back() - view.goal.translation()).norm(), 0.0, 1e-9);
}

TEST(NbvPlanner, GivesUpAGoalAfterRepeatedFailures) {
    const AttributedGrid grid = testing::rooms_with_opening(0.9f, true);
    NbvPlanner planner;
    const Pose2 start{2.0, 2.0, 0.0};
    first_ring(planner, grid, start, 0.0);
    const Proposal cross = planner.propose(grid, start);
    ASSERT_EQ(cross.kind, Proposal::Kind::CrossDoor);
    Outcome refused;
    refused.failure = "refused: the robot would hit an obstacle";
    refused.pose = start;
    planner.report(cross, refused);
    EXPECT_TRUE(planner.blacklist().empty());
    planner.report(cross, refused);
    ASSERT_EQ(planner.blacklist().size(), 1u);
    EXPECT_NE(planner.blacklist()[0].reason.find("refused"), std::string::npos);
    // The door is not proposed again: nothing is left, and the reason names the door.
    const Proposal next = planner.propose(grid, start);
    EXPECT_EQ(next.kind, Proposal::Kind::Finish);
    EXPECT_NE(next.reason.find("no unused door can be crossed (door 0: given up after 2 failed crossings)"),
              std::string::npos) << next.reason;
}

TEST(FrontierPlanner, FrontiersAreUnknownCellsBesideGroundLargeEnough) {
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 3.0f, 0.0f, 2.0f);
    testing::add_wall(points, 0.0f, 3.0f, 0.0f, 0.04f);
    AttributedGrid grid;
    grid.add_points(points);
    grid.update_indirect();
    std::vector<int> labels;
    // The open sides (north, east, west) make one frontier around the floor.
    EXPECT_EQ(label_frontiers(grid, 10, labels), 1);
    EXPECT_EQ(label_frontiers(grid, 100000, labels), 0);
    FrontierPlanner planner;
    const Proposal first = planner.propose(grid, {1.5, 1.0, 0.0});
    EXPECT_EQ(first.scan_yaws_rad.size(), 3u);  // a full set at the start
    planner.report(first, done({0, 1, 2}, 0.0, {1.5, 1.0, 0.0}));
    const Proposal next = planner.propose(grid, {1.5, 1.0, 0.0});
    ASSERT_EQ(next.kind, Proposal::Kind::Scan) << next.reason;
    EXPECT_EQ(next.scan_yaws_rad.size(), 3u);
}

TEST(RemainingUnknown, FrontiersAreReachableWhereTheRobotCanDriveUpToThem) {
    // Two rooms joined by a door, walls all round: nothing unknown borders their floor.
    const RemainingUnknown closed = remaining_unknown(testing::rooms_with_opening(0.9f, true), {2.0, 2.0});
    EXPECT_EQ(closed.frontiers, 0);
    EXPECT_EQ(closed.reachable_frontiers, 0);
    // A walled room (x 0-3) and, 3 m east across unknown space, a floor walled on three sides
    // and open to the north: one frontier, which the robot in the room cannot reach ...
    std::vector<Eigen::Vector3f> points;
    testing::add_floor(points, 0.0f, 3.0f, 0.0f, 2.0f);
    testing::add_wall(points, 0.0f, 3.0f, 0.0f, 0.04f);
    testing::add_wall(points, 0.0f, 3.0f, 1.96f, 2.0f);
    testing::add_wall(points, 0.0f, 0.04f, 0.0f, 2.0f);
    testing::add_wall(points, 2.96f, 3.0f, 0.0f, 2.0f);
    testing::add_floor(points, 6.0f, 9.0f, 0.0f, 2.0f);
    testing::add_wall(points, 6.0f, 9.0f, 0.0f, 0.04f);
    testing::add_wall(points, 6.0f, 6.04f, 0.0f, 2.0f);
    testing::add_wall(points, 8.96f, 9.0f, 0.0f, 2.0f);
    const AttributedGrid grid = testing::grid_of(points);
    const RemainingUnknown from_room = remaining_unknown(grid, {1.5, 1.0});
    EXPECT_EQ(from_room.frontiers, 1);
    EXPECT_NEAR(from_room.frontier_m, 3.0, 0.3);  // along the open north side
    EXPECT_EQ(from_room.reachable_frontiers, 0);
    EXPECT_EQ(from_room.reachable_frontier_m, 0.0);
    // ... and a robot on that floor can.
    const RemainingUnknown on_floor = remaining_unknown(grid, {7.5, 1.0});
    EXPECT_EQ(on_floor.reachable_frontiers, 1);
    EXPECT_NEAR(on_floor.reachable_frontier_m, on_floor.frontier_m, 1e-9);
}

}  // namespace
}  // namespace nbv
