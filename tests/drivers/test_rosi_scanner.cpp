// The RoSi driver end to end on pseudo-terminals: a simulated LMS200 whose lines are cast into a
// world at the simulated rotation unit's true angle of each value, the unit reporting on its own
// line with its own clock, and RosiScanner assembling the image from both as from real devices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <numbers>

#include "nbv/engine/math/median.hpp"
#include "pty_rosi.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

using clock = std::chrono::steady_clock;
using testing::PtyRosi;
double deg(double d) { return d * kPi / 180.0; }

Eigen::Isometry3d scanner_in(const Pose2& pose) { return pose.to_isometry() * RobotDescription{}.T_robot_scanner; }

RosiMount a_mount() {
    RosiMount m;
    m.alpha_zero_rad = deg(0.2), m.tilt_rad = deg(-0.3), m.offset_x_m = 0.01, m.offset_y_m = 0.015;
    return m;
}

TEST(RosiScanner, AnImageThroughThePtyDevicesIsTheWorldSeenAtItsCellsAngles) {
    const WorldMesh world = testing::two_rooms_with_door();
    SimRotationUnitConfig uc;
    uc.turn_period_s = 9.6;  // a half turn in 4.8 s: one 0.5 deg line (37.5 Hz) per degree
    PtyRosi devices(world, scanner_in({3.6, 1.7, deg(20)}), a_mount(), 50, uc);
    RosiScanner scanner(devices.config(50, deg(1.0)));
    const Acquisition a = scanner.acquire();
    ASSERT_TRUE(a.ok()) << a.detail;
    const DepthImage& image = a.image;
    EXPECT_EQ(image.rows, 180);
    EXPECT_EQ(image.cols, 360);
    const RosiTiming& timing = scanner.last_timing();
    EXPECT_EQ(timing.rows_missing, 0);
    // Every valid cell's range is the world's along its angles, within the 1 mm steps and the
    // angles' error: the cells' angles are the ones each value was measured at.
    std::vector<double> errors;
    int valid = 0, unmatched = 0, within = 0;
    for (int i = 0; i < image.size(); ++i) {
        const std::optional<double> d = devices.direct(image.alpha_rad[i], image.beta_rad[i]);
        if (!image.valid(i)) {
            unmatched += d.has_value() && *d < 8.0;
            continue;
        }
        ++valid;
        if (!d) {
            ++unmatched;
            continue;
        }
        errors.push_back(std::abs(*d - image.range_m[i]));
        within += errors.back() < 0.01;
    }
    EXPECT_GT(valid, 60000);
    EXPECT_LT(unmatched, valid / 500);
    EXPECT_GE(within, 0.995 * valid) << within << " of " << valid;
    EXPECT_LT(upper_median(errors), 0.002);
    std::printf("RoSi through ptys: %d valid cells, %.2f%% within 1 cm of the world at their angles, median %.2f mm;"
                " latency %.1f ms after the last line, image %.2f s, line period %.2f ms, reads up to %.1f ms late,"
                " unit clock %+.1f ppm\n",
                valid, 100.0 * within / valid, 1000 * upper_median(errors), 1000 * timing.latency_s, timing.duration_s,
                1000 * timing.line_period_s, 1000 * timing.line_delay_max_s, timing.clock_drift_ppm);
    EXPECT_NEAR(timing.clock_drift_ppm, 60.0, 40.0);
    EXPECT_NEAR(timing.line_period_s, 2.0 / 75.0, 1e-4);
}

TEST(RosiScanner, AUnitWithRemissionGivesTheImageItsRemission) {
    const WorldMesh world = testing::box_room();  // a material a wall
    SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8;
    PtyRosi devices(world, scanner_in({2.5, 2.0, deg(17)}), RosiMount{}, 100, uc);
    RosiScannerConfig c = devices.config(100, deg(1.0));
    c.lms.reflectivity = true;
    RosiScanner scanner(c);
    const Acquisition a = scanner.acquire();
    ASSERT_TRUE(a.ok()) << a.detail;
    int valid = 0, same = 0, close = 0;
    double lo = 1.0, hi = 0.0;
    for (int i = 0; i < a.image.size(); ++i) {
        if (!a.image.valid(i)) continue;
        ++valid;
        const std::optional<float> r = devices.direct_remission(a.image.alpha_rad[i], a.image.beta_rad[i]);
        same += r && std::abs(*r - a.image.remission[i]) <= 1.0f / 255.0f;
        close += r && std::abs(*r - a.image.remission[i]) <= 0.05f;
        lo = std::min(lo, static_cast<double>(a.image.remission[i])), hi = std::max(hi, static_cast<double>(a.image.remission[i]));
    }
    EXPECT_GT(hi - lo, 0.1);  // the walls' materials differ
    // Where two walls meet, the angles' few hundredths of a degree move the sample across.
    std::printf("RoSi remission: %.1f%% of %d cells within 1/255 of the world's at their angles, %.1f%% within 0.05\n",
                100.0 * same / valid, valid, 100.0 * close / valid);
    EXPECT_GE(same, 0.99 * valid);
    // The longer telegrams take longer on the line: the ranges stay where they are.
    const int ranged = devices.within(a.image, 0.01);
    std::printf("RoSi with remission: %.2f%% of the cells within 1 cm of the world at their angles\n", 100.0 * ranged / valid);
    EXPECT_GE(ranged, 0.995 * valid);
}

TEST(RosiScanner, EachValuesAngleIsTheUnitsTrueAngle) {
    const WorldMesh world = testing::box_room();
    SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8, uc.wobble = 0.05;  // a 5% speed wobble between the 20 ms reports
    PtyRosi devices(world, scanner_in({2.5, 2.0, 0.0}), RosiMount{}, 100, uc);
    RosiScanner scanner(devices.config(100, deg(1.0)));
    std::vector<RosiLine> lines;
    std::string why;
    ASSERT_EQ(scanner.collect_lines(2 * kPi, lines, why), DeviceStatus::Ok) << why;
    std::vector<double> errors;
    int matched = 0;
    for (const RosiLine& line : lines) {
        std::vector<std::uint16_t> mm;
        for (float r : line.range_m) mm.push_back(std::isfinite(r) ? static_cast<std::uint16_t>(std::lround(r * 1000)) : 0x1FFF);
        const std::lock_guard<std::mutex> lock(devices.mutex);
        const auto it = devices.truth.find(mm);
        if (it == devices.truth.end()) continue;
        ++matched;
        for (std::size_t j = 0; j < line.axis_rad.size(); ++j) errors.push_back(std::abs(std::remainder(line.axis_rad[j] - it->second[j], 2 * kPi)));  // a turn later, the same values
    }
    EXPECT_GE(matched, static_cast<int>(0.95 * lines.size()));
    std::sort(errors.begin(), errors.end());
    const double p99 = errors[errors.size() * 99 / 100];
    std::printf("RoSi angles: %d lines, each value's axis angle off the truth by median %.4f deg, 99%% %.4f deg, max %.4f deg\n",
                matched, upper_median(errors) * 180 / kPi, p99 * 180 / kPi, errors.back() * 180 / kPi);
    EXPECT_LT(p99, 0.5 * 2 * kPi / 4096 + deg(0.01));  // half the encoder's tick, and 0.01 deg
}

TEST(RosiScanner, AConstantSpeedUnitWithAnIndexGivesAnImage) {
    const WorldMesh world = testing::box_room();
    SimRotationUnitConfig uc;
    uc.kind = SimRotationUnitConfig::Kind::Index, uc.turn_period_s = 2.4, uc.wobble = 0.0;
    PtyRosi devices(world, scanner_in({2.5, 2.0, 0.0}), RosiMount{}, 100, uc);
    RosiScannerConfig c = devices.config(100, deg(2.0));  // 75 lines a second at 150 deg/s
    c.unit.kind = RotationUnitConfig::Kind::Index;
    RosiScanner scanner(c);
    const Acquisition a = scanner.acquire();
    ASSERT_TRUE(a.ok()) << a.detail;
    EXPECT_EQ(scanner.last_timing().rows_missing, 0);
    int valid = 0;
    // Two or three pulses map the clocks: a late report moves the angles (150 deg/s), hence 2 cm.
    const int within = devices.within(a.image, 0.02, &valid);
    EXPECT_EQ(valid, 90 * 180) << "missing " << scanner.last_timing().rows_missing << " lines " << scanner.last_timing().lines;  // a closed room
    EXPECT_GE(within, 0.98 * valid);
}

TEST(RosiScanner, AnImageHoldsNoLineMeasuredBeforeItWasAskedFor) {
    // The LMS200 streams on between images while the robot moves: the lines on their way when
    // the next image is asked for were measured at the old pose.
    const WorldMesh world = testing::two_rooms_with_door();
    SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8;
    const Eigen::Isometry3d A = scanner_in({2.0, 2.0, 0.0}), B = scanner_in({3.2, 1.4, deg(50)});
    PtyRosi devices(world, A, RosiMount{}, 100, uc);
    std::mutex moving;
    Eigen::Isometry3d now = A;
    devices.follow = [&] {
        const std::lock_guard<std::mutex> lock(moving);
        return now;
    };
    RosiScanner scanner(devices.config(100, deg(1.0)));
    ASSERT_TRUE(scanner.acquire().ok());
    for (int k = 0; k < 4; ++k) {
        SCOPED_TRACE(k);
        // Moved, at a random phase of the lines, and asked at once.
        std::this_thread::sleep_for(std::chrono::microseconds(3100 * k));
        {
            const std::lock_guard<std::mutex> lock(moving);
            now = now.isApprox(A) ? B : A;
            devices.T_world_scanner = now;
        }
        const Acquisition a = scanner.acquire();
        ASSERT_TRUE(a.ok()) << a.detail;
        int valid = 0, far = 0;
        for (int i = 0; i < a.image.size(); ++i) {
            if (!a.image.valid(i)) continue;
            ++valid;
            const std::optional<double> d = devices.direct(a.image.alpha_rad[i], a.image.beta_rad[i]);
            far += !d || std::abs(*d - a.image.range_m[i]) > 0.05;
        }
        EXPECT_GT(valid, 25000);  // of 32400 cells: the door's view beyond the range
        EXPECT_LT(far, valid / 1000) << far << " of " << valid << " cells more than 5 cm from the world at the new pose";
    }
}

TEST(RosiScanner, CorruptedLinesLeaveTheirGapAndTheImageStaysRight) {
    const WorldMesh world = testing::box_room();
    SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8;
    PtyRosi devices(world, scanner_in({2.5, 2.0, 0.0}), RosiMount{}, 100, uc);
    RosiScanner scanner(devices.config(100, deg(1.0)));
    std::thread spoiler([&] {
        for (int k = 0; k < 6; ++k) {
            std::this_thread::sleep_for(std::chrono::milliseconds(250));
            devices.lms->corrupt_next(1);
        }
    });
    const Acquisition a = scanner.acquire();
    spoiler.join();
    ASSERT_TRUE(a.ok()) << a.detail;
    int valid = 0;
    const int within = devices.within(a.image, 0.01, &valid);
    EXPECT_GE(within, 0.99 * valid);
    EXPECT_LE(scanner.last_timing().rows_missing, 6);
}

TEST(RosiScanner, SilentLostAndInterruptedDevicesEndTheImageWithTheirWords) {
    const WorldMesh world = testing::box_room();
    SimRotationUnitConfig uc;
    uc.turn_period_s = 4.8;
    PtyRosi devices(world, scanner_in({2.5, 2.0, 0.0}), RosiMount{}, 100, uc);
    RosiScannerConfig c = devices.config(100, deg(1.0));
    c.image_timeout_s = 1.0;
    RosiScanner scanner(c);
    devices.unit.silence(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));  // the window forgets nothing; no new report
    Acquisition a = scanner.acquire();
    // Reports from before the silence cover no new line: the unit never reports past them.
    EXPECT_EQ(a.status, DeviceStatus::Timeout);
    EXPECT_NE(a.detail.find("rotation unit"), std::string::npos) << a.detail;
    devices.unit.silence(false);
    // Interrupted from another thread: within a tenth of a second, and sticky.
    std::thread stop([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        scanner.interrupt();
    });
    const clock::time_point t0 = clock::now();
    a = scanner.acquire();
    stop.join();
    EXPECT_EQ(a.status, DeviceStatus::Interrupted);
    EXPECT_LT(std::chrono::duration<double>(clock::now() - t0).count(), 0.9);
    EXPECT_EQ(scanner.acquire().status, DeviceStatus::Interrupted);
    // The cables pulled: each device lost, by name.
    RosiScanner fresh(c);
    devices.unit.unplug();
    a = fresh.acquire();
    EXPECT_EQ(a.status, DeviceStatus::DeviceLost);
    EXPECT_NE(a.detail.find("rotation unit"), std::string::npos) << a.detail;
}

TEST(RosiScanner, AnLms200PulledMidImageIsLost) {
    const WorldMesh world = testing::box_room();
    PtyRosi devices(world, scanner_in({2.5, 2.0, 0.0}), RosiMount{}, 100, SimRotationUnitConfig{});
    RosiScanner scanner(devices.config(100, deg(1.0)));
    std::thread pull([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1500));
        devices.lms->unplug();
    });
    const Acquisition a = scanner.acquire();
    pull.join();
    EXPECT_EQ(a.status, DeviceStatus::DeviceLost);
    EXPECT_NE(a.detail.find("LMS200"), std::string::npos) << a.detail;
}

TEST(RosiScanner, BadConfigurationsAreRefusedByName) {
    RosiScannerConfig c;
    c.lms.port = "/dev/null", c.unit.port = "/dev/null";
    c.beta_step_rad = deg(0.7);
    EXPECT_THROW(RosiScanner{c}, std::invalid_argument);
    c.beta_step_rad = deg(1.0), c.mirror_hz = 0.0;
    EXPECT_THROW(RosiScanner{c}, std::invalid_argument);
    c.mirror_hz = 75.0, c.unit.baud = 1234;
    EXPECT_THROW(RosiScanner{c}, std::invalid_argument);
}

}  // namespace
}  // namespace nbv::drivers
