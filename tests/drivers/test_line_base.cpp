// The serial base (docs/BASE_PROTOCOL.md) against the simulator's base behind a pty: motions,
// odometry, a contact, a base that does not answer, an interrupt and a pulled cable.
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <thread>

#include "nbv/drivers/base/line_base.hpp"
#include "nbv/drivers/sim/simulated_line_base.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

LineBaseConfig config_for(const SimulatedLineBase& unit, const Pose2& start) {
    LineBaseConfig c;
    c.port = unit.line_path();
    c.start = start;
    c.answer_margin_s = 0.5;
    return c;
}

/// The simulator's base in a box room behind a pty, and the driver on the pty's other end.
struct BaseOnAPty {
    const Pose2 start{1.5, 2.0, 0.0};
    const WorldMesh room = testing::box_room();
    SimulatedRobot sim{room, start, RobotDescription{}};
    SimulatedLineBase unit{sim.base()};
    LineBase base{config_for(unit, start)};
};

TEST(LineBase, MotionsAndOdometryThroughTheLine) {
    BaseOnAPty t;
    auto& [start, room, sim, unit, base] = t;
    MotionResult r = base.translate(1.2);
    ASSERT_TRUE(r.completed) << r.reason;
    EXPECT_NEAR(r.moved_m, 1.2, 1e-6);
    r = base.rotate(deg_to_rad(90));
    ASSERT_TRUE(r.completed) << r.reason;
    r = base.translate(0.8);
    ASSERT_TRUE(r.completed) << r.reason;
    // The odometry follows the simulated base's (its report after each motion).
    const Pose2 got = base.odometry(), want = sim.base().odometry();
    EXPECT_NEAR(got.x_m, want.x_m, 1e-4);
    EXPECT_NEAR(got.y_m, want.y_m, 1e-4);
    EXPECT_NEAR(got.yaw_rad, want.yaw_rad, 1e-4);
    // Into the wall: the contact, how far it got and where the contact was.
    r = base.translate(5.0);
    EXPECT_FALSE(r.completed);
    EXPECT_EQ(r.status, DeviceStatus::Ok);
    EXPECT_GE(r.blocked_after_m, 0.0) << r.reason;
    EXPECT_LT(r.moved_m, 5.0);
    EXPECT_EQ(base.lines_refused(), 0);
}

TEST(LineBase, ASilentBaseIsStoppedAndAnInterruptEndsTheMotion) {
    BaseOnAPty t;
    auto& [start, room, sim, unit, base] = t;
    unit.ignore_motions(true);
    MotionResult r = base.translate(0.5);  // 0.5 s at 1 m/s and the 0.5 s margin
    EXPECT_EQ(r.status, DeviceStatus::Timeout);
    EXPECT_NE(r.reason.find("did not finish"), std::string::npos) << r.reason;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(unit.stops_heard(), 1);
    std::thread stop([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        base.interrupt();
    });
    const auto t0 = std::chrono::steady_clock::now();
    r = base.translate(3.0);
    stop.join();
    EXPECT_EQ(r.status, DeviceStatus::Interrupted);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
    EXPECT_EQ(base.rotate(1.0).status, DeviceStatus::Interrupted);  // sticky
}

TEST(LineBase, ABaseThatReportsNoOdometryIsNotDriven) {
    int device = -1, line = -1;
    char name[128] = {};
    ASSERT_EQ(::openpty(&device, &line, name, nullptr, nullptr), 0);  // a line nobody speaks on
    LineBaseConfig c;
    c.port = name;
    c.answer_margin_s = 0.3;
    {
        LineBase base(c);
        const MotionResult r = base.translate(1.0);
        EXPECT_EQ(r.status, DeviceStatus::Timeout);
        EXPECT_NE(r.reason.find("reports no odometry"), std::string::npos) << r.reason;
        EXPECT_FALSE(r.completed);
    }
    ::close(device), ::close(line);
}

TEST(LineBase, APulledCableIsTheDeviceLost) {
    BaseOnAPty t;
    auto& [start, room, sim, unit, base] = t;
    unit.ignore_motions(true);
    std::thread pull([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        unit.unplug();
    });
    const MotionResult r = base.translate(2.0);
    pull.join();
    EXPECT_EQ(r.status, DeviceStatus::DeviceLost);
    EXPECT_NE(r.reason.find("is gone"), std::string::npos) << r.reason;
    LineBaseConfig bad = config_for(unit, start);
    bad.max_speed_mps = 0.0;
    EXPECT_THROW(LineBase{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace nbv::drivers
