// The simulated devices fail as data and honour interrupt(): configured faults (a timeout, a
// device lost) come back as statuses at the request they were set for; in real time
// (SimulationConfig::pace) an interrupt from another thread cuts an image short (discarded) or a
// drive (stopped where it was, the distance counted), and every later request ends at once.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

/// Calls interrupt() on `device` after `after` on a thread of its own (joined on destruction).
template <typename Device>
struct LaterInterrupt {
    LaterInterrupt(Device& device, std::chrono::milliseconds after)
        : thread([&device, after] {
              std::this_thread::sleep_for(after);
              device.interrupt();
          }) {}
    ~LaterInterrupt() { thread.join(); }
    std::thread thread;
};

TEST(SimulatedFaults, ConfiguredFaultsComeBackAsStatusesAtTheirRequest) {
    const WorldMesh room = testing::box_room();
    SimulationConfig config;
    config.scanner.faults = {{1, DeviceStatus::Timeout}, {3, DeviceStatus::DeviceLost}};
    config.base.faults = {{0, DeviceStatus::Timeout}};
    SimulatedRobot sim(room, {3, 2.5, 0}, RobotDescription{}, config);
    EXPECT_TRUE(sim.scanner().acquire().ok());
    const double before = sim.base().time_s();
    const Acquisition timed_out = sim.scanner().acquire();
    EXPECT_EQ(timed_out.status, DeviceStatus::Timeout);
    EXPECT_EQ(timed_out.image.size(), 0u);
    EXPECT_NE(timed_out.detail.find("timeout"), std::string::npos) << timed_out.detail;
    EXPECT_NEAR(sim.base().time_s() - before, config.scanner.image_duration_s, 1e-9);  // it waited
    EXPECT_TRUE(sim.scanner().acquire().ok());
    EXPECT_EQ(sim.scanner().acquire().status, DeviceStatus::DeviceLost);

    const MotionResult failed = sim.base().translate(1.0);
    EXPECT_EQ(failed.status, DeviceStatus::Timeout);
    EXPECT_FALSE(failed.completed);
    EXPECT_EQ(failed.moved_m, 0.0);
    EXPECT_NEAR(sim.true_pose().x_m, 3.0, 1e-12);  // it did not move
    const MotionResult moved = sim.base().translate(1.0);
    EXPECT_TRUE(moved.completed) << moved.reason;
    EXPECT_EQ(moved.status, DeviceStatus::Ok);
}

TEST(SimulatedFaults, InRealTimeAnInterruptCutsAnImageShortAndDiscardsIt) {
    const WorldMesh room = testing::box_room();
    SimulationConfig config;
    config.pace = 1.0;  // a 10 s image takes 10 s
    SimulatedRobot sim(room, {3, 2.5, 0}, RobotDescription{}, config);
    Acquisition cut;
    {
        const LaterInterrupt interrupt(sim.scanner(), std::chrono::milliseconds(300));
        cut = sim.scanner().acquire();
    }
    EXPECT_EQ(cut.status, DeviceStatus::Interrupted);
    EXPECT_EQ(cut.image.size(), 0u);
    // The clock counts the part of the image that passed, not the whole 10 s.
    EXPECT_GT(sim.base().time_s(), 0.0);
    EXPECT_LT(sim.base().time_s(), 0.5 * config.scanner.image_duration_s);
    // Sticky: the next request ends at once, also the base's.
    EXPECT_EQ(sim.scanner().acquire().status, DeviceStatus::Interrupted);
    EXPECT_EQ(sim.base().rotate(1.0).status, DeviceStatus::Interrupted);
}

TEST(SimulatedFaults, InRealTimeAnInterruptStopsADriveWhereItIs) {
    const WorldMesh room = testing::box_room(12.0f, 5.0f);
    SimulationConfig config;
    config.pace = 1.0;
    SimulatedRobot sim(room, {1.0, 2.5, 0}, RobotDescription{}, config);
    MotionResult cut;
    {
        const LaterInterrupt interrupt(sim.base(), std::chrono::milliseconds(300));
        cut = sim.base().translate(9.0);  // 6 s at 1.5 m/s
    }
    EXPECT_EQ(cut.status, DeviceStatus::Interrupted);
    EXPECT_FALSE(cut.completed);
    EXPECT_GT(cut.moved_m, 0.0);
    EXPECT_LT(cut.moved_m, 4.5);
    EXPECT_NEAR(sim.true_pose().x_m, 1.0 + cut.moved_m, 1e-9);
    EXPECT_NEAR(sim.base().time_s(), cut.moved_m / config.base.max_speed_mps, 1e-9);
    EXPECT_NE(cut.reason.find("interrupted after"), std::string::npos) << cut.reason;
    EXPECT_EQ(sim.base().translate(1.0).status, DeviceStatus::Interrupted);
    EXPECT_NEAR(sim.true_pose().x_m, 1.0 + cut.moved_m, 1e-9);
}

TEST(SimulatedFaults, AsFastAsItGoesAnInterruptEndsTheNextRequestAtOnce) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot sim(room, {3, 2.5, 0}, RobotDescription{});
    sim.scanner().interrupt();
    EXPECT_EQ(sim.scanner().acquire().status, DeviceStatus::Interrupted);
    EXPECT_EQ(sim.base().translate(1.0).status, DeviceStatus::Interrupted);
    EXPECT_NEAR(sim.true_pose().x_m, 3.0, 1e-12);
    EXPECT_EQ(sim.base().time_s(), 0.0);
}

}  // namespace
}  // namespace nbv::drivers
