// The map's pose graph in a mission: one image's registration against the model injected 2 deg
// and 20 cm off is followed by the map without the graph (the mission ends in a broken map);
// with it, the image's pairwise registrations and the odometry outvote it: the mission's log
// shows the edge left out and the image's pose is restored.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "nbv/engine/math/angles.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

constexpr int kFaulty = 5;

struct FaultyRun {
    double faulty_error_m = 0.0;    ///< of the faulty image's final pose, from the truth
    double faulty_error_deg = 0.0;
    double worst_error_m = 0.0;     ///< of any image
    int left_out_edges_of_faulty = 0;  ///< "graph" log entries leaving out its edges
    std::string first_left_out;
    int images = 0;
};

FaultyRun run_with_fault(bool graph) {
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const RobotDescription robot;
    drivers::SimulatedRobot sim(world, {4.6, 4.0, 0.0}, robot);
    MissionParams params;
    // The faulty image 5, then the ring behind the door (6-8), whose registrations outvote it.
    // (Beyond, this mission's corridor images 9-11 ended 13 cm off along the corridor: image 9
    // did not converge after a 4.2 m drive and image 10 registered 32 cm from its odometry
    // guess, more than the graph's odometry can outvote; a corridor registration, issue 23.)
    params.max_scans = 9;
    params.grid.floor_z_m = world.floor_z();
    params.map.graph.enabled = graph;
    // In the image's own frame: its registration against the model puts it 2 deg and 20 cm off.
    Eigen::Isometry3d fault = Eigen::Isometry3d::Identity();
    fault.linear() = Eigen::AngleAxisd(deg_to_rad(2.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    fault.translation() = Eigen::Vector3d(0.2, 0.0, 0.0);
    params.map.inject_fault = [fault](int index, IcpResult& r) {
        if (index == kFaulty) r.T_target_source = r.T_target_source * fault;
    };
    NbvPlanner planner;
    Mission mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params);
    std::vector<Eigen::Isometry3d> truth;
    mission.on_image([&](const TakenImage&) {
        truth.push_back(sim.true_pose().to_isometry(world.floor_z()) * robot.T_robot_scanner);
    });
    mission.run();
    FaultyRun run;
    run.images = static_cast<int>(mission.map().size());
    for (std::size_t i = 0; i < mission.map().size(); ++i) {
        const Eigen::Isometry3d e = truth[i].inverse() * mission.map().scan(static_cast<int>(i)).T_map_scan;
        const double m = e.translation().norm();
        run.worst_error_m = std::max(run.worst_error_m, m);
        if (static_cast<int>(i) == kFaulty) {
            run.faulty_error_m = m;
            run.faulty_error_deg = rad_to_deg(Eigen::AngleAxisd(e.linear()).angle());
        }
    }
    const std::string name = mission.map().scan(kFaulty).name;
    for (const LogEntry& e : mission.log()) {
        if (e.event == MissionEvent::Graph && e.text.find("-> " + name) != std::string::npos) {
            if (run.left_out_edges_of_faulty++ == 0) run.first_left_out = e.text;
        }
    }
    std::printf("graph %s: %d images; image %d off by %.3f m %.2f deg, worst image %.3f m, %d of its edges left out%s%s\n",
                graph ? "on" : "off", run.images, kFaulty, run.faulty_error_m, run.faulty_error_deg, run.worst_error_m,
                run.left_out_edges_of_faulty, run.first_left_out.empty() ? "" : ": ", run.first_left_out.c_str());
    return run;
}

TEST(MissionGraph, AWrongRegistrationIsFollowedWithoutTheGraph) {
    const FaultyRun run = run_with_fault(false);
    ASSERT_GT(run.images, kFaulty);
    EXPECT_GT(run.faulty_error_m, 0.1);
    EXPECT_GT(run.faulty_error_deg, 1.0);
}

TEST(MissionGraph, AWrongRegistrationIsOutvotedAndTheMapRestored) {
    const FaultyRun run = run_with_fault(true);
    EXPECT_GE(run.images, kFaulty + 4);  // the mission went on
    EXPECT_GE(run.left_out_edges_of_faulty, 1);
    EXPECT_NE(run.first_left_out.find("chi-square"), std::string::npos);
    EXPECT_LT(run.faulty_error_m, 0.05);
    EXPECT_LT(run.faulty_error_deg, 0.5);
    EXPECT_LT(run.worst_error_m, 0.05);
}

TEST(MissionGraph, AnImageRefusedOnTheWayIsRegisteredAtTheMissionsEnd) {
    // Image 5's first registrations are refused (as if they had not converged): it keeps its
    // odometry guess, out of the model, until the mission ends; then the final map registers it.
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const RobotDescription robot;
    drivers::SimulatedRobot sim(world, {4.6, 4.0, 0.0}, robot);
    MissionParams params;
    params.max_scans = 9;
    params.grid.floor_z_m = world.floor_z();
    bool ended = false;
    params.map.inject_fault = [&ended](int index, IcpResult& r) {
        if (index == kFaulty && !ended) r.rejection = Rejection::NotConverged;
    };
    NbvPlanner planner;
    Mission mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params);
    std::vector<Eigen::Isometry3d> truth;
    mission.on_image([&](const TakenImage& image) {
        truth.push_back(sim.true_pose().to_isometry(world.floor_z()) * robot.T_robot_scanner);
        // From the last image on, registrations are no longer refused: the end's try succeeds.
        ended = image.index + 1 == params.max_scans;
    });
    mission.run();
    ASSERT_EQ(mission.map().size(), 9u);
    ASSERT_TRUE(ended);
    const MappedScan& s = mission.map().scan(kFaulty);
    EXPECT_TRUE(s.registered) << s.failure;
    EXPECT_LT((truth[kFaulty].translation() - s.T_map_scan.translation()).norm(), 0.03);
    const auto said = std::find_if(mission.log().begin(), mission.log().end(), [&](const LogEntry& e) {
        return e.text.rfind(s.name + ": registered at the mission's end", 0) == 0;
    });
    EXPECT_NE(said, mission.log().end());
}

}  // namespace
}  // namespace nbv
