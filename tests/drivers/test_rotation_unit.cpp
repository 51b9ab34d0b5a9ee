// The rotation unit's angle from its reports: an encoder turning at a varying speed through the
// count's wrap and the clock's wrap, interpolated against the true angle; a constant-speed unit
// between index pulses; malformed, out-of-range and out-of-order lines refused with their words.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "nbv/drivers/lms/rotation_unit.hpp"

namespace nbv::drivers {
namespace {

/// The true angle: half a turn in 10 s with a 5% wobble in speed.
double truth_rad(double t) { return M_PI * t / 10.0 + 0.05 * std::sin(t); }

TEST(RotationUnit, AnEncoderIsInterpolatedThroughItsCountsAndClocksWraps) {
    const std::uint32_t n = 4096;
    EncoderAngles unit(n);
    std::string why;
    // Reports every 20 ms from 4290 s on the unit's clock: its 32-bit microseconds wrap at
    // 4294.967 s, and the count wraps every turn.
    const double t0 = 4290.0;
    for (int k = 0; k <= 1000; ++k) {
        const double t = t0 + 0.02 * k;
        const double turns = truth_rad(t - t0) / (2.0 * M_PI) + 0.9;  // starts near the count's end
        const auto ticks = static_cast<std::uint32_t>(std::llround(turns * n)) % n;
        const auto micros = static_cast<std::uint32_t>(std::llround(std::fmod(t, 4294.967296) * 1e6));
        ASSERT_TRUE(unit.take("A " + std::to_string(ticks) + " " + std::to_string(micros), why)) << why;
    }
    EXPECT_EQ(unit.samples(), 1001u);
    // Between reports the interpolation is within the encoder's step and the wobble's curvature.
    double worst = 0.0;
    const double first = *unit.angle_rad(t0);
    for (double t = t0; t <= t0 + 20.0; t += 0.0137) {
        const auto a = unit.angle_rad(t);
        ASSERT_TRUE(a) << t;
        worst = std::max(worst, std::abs((*a - first) - (truth_rad(t - t0) - truth_rad(0.0))));
    }
    EXPECT_LT(worst, 1.5 * 2.0 * M_PI / n);  // within the two reports' half steps (0.088 deg a step)
    EXPECT_FALSE(unit.angle_rad(t0 - 1.0));
    EXPECT_FALSE(unit.angle_rad(t0 + 21.0));
}

TEST(RotationUnit, AConstantSpeedUnitIsInterpolatedBetweenIndexPulses) {
    IndexedAngles unit;
    std::string why;
    EXPECT_FALSE(unit.angle_rad(0.0));
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(unit.take("I " + std::to_string(1000000 + 20000000 * k), why)) << why;
    EXPECT_NEAR(*unit.angle_rad(1.0), 0.0, 1e-12);
    EXPECT_NEAR(*unit.angle_rad(16.0), 1.5 * M_PI, 1e-9);   // 15 s into a 20 s turn: three quarters
    EXPECT_NEAR(*unit.angle_rad(31.0), 3.0 * M_PI, 1e-9);   // half way through the second
    EXPECT_NEAR(*unit.angle_rad(61.0), 6.0 * M_PI, 1e-9);
    EXPECT_FALSE(unit.angle_rad(61.5));  // after the last pulse: not known yet
}

TEST(RotationUnit, WhatTheUnitCannotHaveMeantIsRefusedByItsWords) {
    EncoderAngles unit(1000);
    std::string why;
    EXPECT_FALSE(unit.take("B 1 2", why));
    EXPECT_NE(why.find("A <ticks> <micros>"), std::string::npos) << why;
    EXPECT_FALSE(unit.take("A 12x 5", why));
    EXPECT_FALSE(unit.take("A -1 5", why));
    EXPECT_FALSE(unit.take("A 1 99999999999", why));  // beyond 32 bits
    EXPECT_FALSE(unit.take("A 1000 5", why));
    EXPECT_NE(why.find("beyond the turn's 1000"), std::string::npos) << why;
    ASSERT_TRUE(unit.take("A 10 5000", why));
    EXPECT_FALSE(unit.take("A 11 4000", why));  // earlier than the last, not a wrap
    EXPECT_NE(why.find("not after the last"), std::string::npos) << why;
    EXPECT_TRUE(unit.take("A 11 6000\r", why)) << why;  // a CR from a terminal line is fine
    EXPECT_EQ(unit.samples(), 2u);
    EXPECT_THROW(EncoderAngles(0), std::invalid_argument);
    IndexedAngles index;
    EXPECT_FALSE(index.take("I", why));
    EXPECT_FALSE(index.take("I 5 6", why));
}

}  // namespace
}  // namespace nbv::drivers
