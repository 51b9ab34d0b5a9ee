// A mission whose devices fail, or that is interrupted, in the two-room world: a scanner timeout
// is tried again and the mission goes on; a device lost ends it DeviceFault, saying which; the
// operator's interrupt from another thread cuts a real-time image short, the image is discarded
// (never registered) and the proposal abandoned (the planner not told), the mission Stopped.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

struct Rig {
    explicit Rig(drivers::SimulationConfig config)
        : sim(world, Pose2{2.0, 2.0, 0.0}, robot, config),
          mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, [&] {
              MissionParams p;
              p.grid.floor_z_m = world.floor_z();
              p.max_scans = 6;
              return p;
          }()) {}
    int events(MissionEvent kind) const {
        int n = 0;
        for (const LogEntry& e : mission.log()) n += e.event == kind;
        return n;
    }
    drivers::WorldMesh world = testing::two_rooms_with_door();
    RobotDescription robot;
    drivers::SimulatedRobot sim;
    NbvPlanner planner;
    Mission mission;
};

TEST(MissionDevices, AScannerTimeoutIsTriedAgainAndTheMissionGoesOn) {
    drivers::SimulationConfig config;
    config.scanner.faults = {{1, DeviceStatus::Timeout}};
    Rig run(config);
    run.mission.run();
    EXPECT_EQ(run.mission.end(), MissionEnd::ImageLimit) << run.mission.end_reason();
    EXPECT_EQ(run.mission.map().size(), 6u);
    EXPECT_EQ(run.events(MissionEvent::Device), 1);
}

TEST(MissionDevices, ADeviceLostEndsTheMissionSayingWhich) {
    for (const bool scanner : {true, false}) {
        SCOPED_TRACE(scanner ? "the scanner" : "the base");
        drivers::SimulationConfig config;
        if (scanner) config.scanner.faults = {{2, DeviceStatus::DeviceLost}};
        else config.base.faults = {{1, DeviceStatus::DeviceLost}};
        Rig run(config);
        run.mission.run();
        EXPECT_EQ(run.mission.end(), MissionEnd::DeviceFault);
        EXPECT_NE(run.mission.end_reason().find(scanner ? "the scanner: device lost" : "the base: device lost"),
                  std::string::npos) << run.mission.end_reason();
        EXPECT_LT(run.mission.map().size(), 6u);
        EXPECT_EQ(run.mission.log().back().event, MissionEvent::Outcome);  // the proposal abandoned
    }
    // Timeouts beyond the retries end it too.
    drivers::SimulationConfig config;
    config.scanner.faults = {{1, DeviceStatus::Timeout}, {2, DeviceStatus::Timeout}, {3, DeviceStatus::Timeout}};
    Rig run(config);
    run.mission.run();
    EXPECT_EQ(run.mission.end(), MissionEnd::DeviceFault);
    EXPECT_NE(run.mission.end_reason().find("3 times in a row"), std::string::npos) << run.mission.end_reason();
    EXPECT_EQ(run.mission.map().size(), 1u);
}

TEST(MissionDevices, AnInterruptCutsTheImageShortAndTheMissionStops) {
    drivers::SimulationConfig config;
    Rig run(config);
    run.mission.execute(run.mission.propose());  // the first image, as fast as it goes
    ASSERT_EQ(run.mission.map().size(), 1u);
    const ExplorationMode mode = run.mission.planner().mode();
    // The ring in real time: a 2.1 s turn, then a 10 s image, interrupted 0.9 s into it.
    drivers::SimulationConfig paced;
    paced.pace = 1.0;
    paced.counters = run.sim.counters();
    drivers::SimulatedRobot sim(run.world, run.sim.true_pose(), run.robot, paced);
    NbvPlanner planner;
    Mission mission(sim.scanner(), sim.camera(), sim.base(), run.robot, planner, [&] {
        MissionParams p;
        p.grid.floor_z_m = run.world.floor_z();
        return p;
    }(), run.mission.checkpoint(), {run.mission.map().scan(0).cloud});
    const double clock_before = sim.base().time_s();
    const Proposal ring = mission.propose();
    std::thread stopper([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(3000));
        mission.interrupt("stopped by the operator");
    });
    const Outcome outcome = mission.execute(ring);
    stopper.join();
    EXPECT_FALSE(outcome.completed);
    EXPECT_EQ(mission.end(), MissionEnd::Stopped);
    EXPECT_NE(mission.end_reason().find("stopped by the operator"), std::string::npos) << mission.end_reason();
    EXPECT_NE(mission.end_reason().find("discarded"), std::string::npos) << mission.end_reason();
    EXPECT_EQ(mission.map().size(), 1u);  // nothing half-registered
    EXPECT_LT(sim.base().time_s() - clock_before, 7.0);  // well within the turn and the 10 s image (simulated time)
    EXPECT_EQ(planner.mode(), mode);  // not told: a resumed mission proposes the ring again
}

}  // namespace
}  // namespace nbv
