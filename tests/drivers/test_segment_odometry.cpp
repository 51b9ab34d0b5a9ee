// SegmentOdometry: a drive or turn made of many small steps drifts as one motion of the same size
// does on the simulated base (the mission's odometry model), not sqrt(steps) times less.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nbv/drivers/sim/segment_odometry.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv::drivers {
namespace {

double rms(const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x * x;
    return std::sqrt(s / static_cast<double>(v.size()));
}

TEST(SegmentOdometry, ASteppedDriveOrTurnDriftsAsOneMotionOfItsSize) {
    const OdometryNoise noise;  // 2% of the distance, 1 deg per metre, 1% of a turn
    std::vector<double> along, heading, turn;
    for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
        SegmentOdometry odometry(noise, {}, seed);
        for (int i = 0; i < 100; ++i) odometry.step(0.02, 0.0);  // 2 m in 100 steps
        odometry.step(0.0, 0.0);                                 // stood: the segment ends
        along.push_back(odometry.pose().x_m - 2.0);
        heading.push_back(odometry.pose().yaw_rad);
        for (int i = 0; i < 50; ++i) odometry.step(0.0, deg_to_rad(1.8));  // a quarter turn in 50 steps
        turn.push_back(wrap_angle(odometry.pose().yaw_rad - heading.back() - deg_to_rad(90.0)));
    }
    std::printf("2 m in 100 steps: distance sigma %.2f cm (one motion: 4.00), heading sigma %.2f deg (2.00); a quarter "
                "turn in 50 steps: %.3f deg (0.900)\n", 100 * rms(along), rad_to_deg(rms(heading)), rad_to_deg(rms(turn)));
    EXPECT_NEAR(rms(along), 0.04, 0.004);
    EXPECT_NEAR(rad_to_deg(rms(heading)), 2.0, 0.2);
    EXPECT_NEAR(rad_to_deg(rms(turn)), 0.9, 0.09);
    // A new segment draws anew: the same steps after a stop do not repeat the errors.
    SegmentOdometry odometry(noise, {}, 5);
    odometry.step(1.0, 0.0);
    const double first = odometry.pose().x_m - 1.0;
    odometry.step(0.0, 0.0);
    odometry.step(1.0, 0.0);
    EXPECT_NE(odometry.pose().x_m - 2.0, 2.0 * first);
}

}  // namespace
}  // namespace nbv::drivers
