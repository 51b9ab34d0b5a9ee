// RoSi assembly from timed LMS lines, the mount's calibration and the minimum-delay clock fit,
// on lines cast into a box room (no driver: the engine's pure part).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "nbv/engine/acquisition/rosi_assembly.hpp"
#include "nbv/engine/acquisition/rosi_calibration.hpp"
#include "nbv/engine/math/minimum_delay_fit.hpp"
#include "nbv/engine/math/random.hpp"

namespace nbv {
namespace {


/// A box room around the scanner (scanner frame: z forward, x up), walls at these distances.
struct BoxRoom {
    Eigen::Vector3d lo{-0.85, -2.1, -1.6}, hi{1.6, 2.6, 3.4};
    /// The range from `origin` along unit `dir` to the first wall (the origin inside).
    double cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
        double t = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
            if (dir[k] > 1e-12) t = std::min(t, (hi[k] - origin[k]) / dir[k]);
            if (dir[k] < -1e-12) t = std::min(t, (lo[k] - origin[k]) / dir[k]);
        }
        return t;
    }
};

/// Lines of a unit turning at `rate` (rad per line) from `start_rad`, each line sweeping
/// `sweep_turn_rad` of axis angle, cast with the true `mount` and Gaussian range noise.
std::vector<RosiLine> cast_lines(const BoxRoom& room, const LmsSweep& sweep, const RosiMount& mount, int count,
                                 double start_rad, double rate, double sweep_turn_rad, double noise_m,
                                 std::uint64_t seed = 3) {
    Rng rng(seed);
    std::vector<RosiLine> lines(count);
    for (int k = 0; k < count; ++k) {
        RosiLine& line = lines[k];
        for (int j = 0; j < sweep.values; ++j) {
            const double axis = start_rad + k * rate + sweep_turn_rad * j / (sweep.values - 1);
            line.axis_rad.push_back(axis);
            const double a = sweep.first_angle_rad + j * sweep.step_rad;
            // The beam's origin and direction from the mounted point at ranges 0 and 1.
            const Eigen::Vector3d o = mounted_point(mount, a, axis, 0.0);
            const Eigen::Vector3d dir = (mounted_point(mount, a, axis, 1.0) - o).normalized();
            line.range_m.push_back(static_cast<float>(room.cast(o, dir) + rng.normal() * noise_m));
        }
    }
    return lines;
}

double deg(double d) { return d * kPi / 180.0; }

TEST(MinimumDelayFit, FollowsTheLeastDelayedSamplesNotTheJitter) {
    // A device clock 40 ppm fast and 12.5 s off, reports delayed 0.2-9 ms (and 1 in 10 by 40 ms).
    Rng rng(7);
    std::vector<double> unit, host;
    for (int k = 0; k < 500; ++k) {
        const double u = 1000.0 + 0.02 * k;
        double delay = 0.0002 + 0.0088 * rng.uniform();
        if (k % 10 == 3) delay += 0.04;
        unit.push_back(u);
        host.push_back(12.5 + u * (1.0 - 40e-6) + delay);
    }
    const std::optional<LinearMap> fit = fit_minimum_delay(unit, host);
    ASSERT_TRUE(fit);
    EXPECT_NEAR(fit->slope, 1.0 - 40e-6, 2e-6);
    for (double u : {1000.0, 1005.0, 1009.98}) EXPECT_NEAR((*fit)(u), 12.5 + u * (1.0 - 40e-6), 0.0006);
    for (std::size_t k = 0; k < unit.size(); ++k) EXPECT_GE(host[k] - (*fit)(unit[k]), -1e-9);
    EXPECT_NEAR(fit->inverse((*fit)(1003.0)), 1003.0, 1e-9);
    // Too few samples or time going backwards: no fit.
    EXPECT_FALSE(fit_minimum_delay(std::vector<double>{1.0}, std::vector<double>{1.0}));
    EXPECT_FALSE(fit_minimum_delay(std::vector<double>{1.0, 1.0}, std::vector<double>{1.0, 2.0}));
}

TEST(RosiAssembly, EveryCellIsItsValuesMountedPointNearItsNominalAngles) {
    const RosiGeometry g;  // 180 x 360
    const LmsSweep sweep = LmsSweep::for_geometry(g);
    EXPECT_EQ(sweep.values, 361);
    RosiMount mount;
    mount.offset_x_m = 0.01, mount.offset_y_m = -0.02, mount.tilt_rad = deg(0.4), mount.alpha_zero_rad = deg(-0.3);
    mount.beta_zero_rad = deg(17);
    const BoxRoom room;
    // 0.93 deg per line from an arbitrary phase, 1.3 half turns: rows from both half turns.
    const auto lines = cast_lines(room, sweep, mount, 252, deg(211.4), deg(0.93), deg(0.5), 0.0);
    RosiAssemblyReport report;
    const DepthImage image = assemble_rosi_image(lines, g, mount, &report);
    EXPECT_EQ(report.rows_missing, 0);
    EXPECT_EQ(report.lines_used, 180);
    EXPECT_LE(report.max_row_offset_rad, deg(0.93) / 2 + 1e-9);
    const DepthImage nominal = DepthImage::empty(g);
    double worst = 0.0;
    for (int i = 0; i < image.size(); ++i) {
        ASSERT_TRUE(image.valid(i));
        // Near its nominal direction (beta alone means little near the axis).
        const Eigen::Vector3d seen = rosi_direction(image.alpha_rad[i], image.beta_rad[i]);
        const Eigen::Vector3d meant = rosi_direction(nominal.alpha_rad[i], nominal.beta_rad[i]);
        EXPECT_LT(std::acos(std::min(1.0, seen.dot(meant))), deg(3.0)) << i;  // the mount errors, the line's turn
        EXPECT_NEAR(image.alpha_rad[i], nominal.alpha_rad[i], deg(3.0)) << i;
        // The cell's point lies on the room's walls: the cell's angles give the value's point.
        const Eigen::Vector3d p = image.point(i).cast<double>();
        const double to_wall = std::min((p - room.lo).cwiseAbs().minCoeff(), (p - room.hi).cwiseAbs().minCoeff());
        worst = std::max(worst, to_wall);
    }
    EXPECT_LT(worst, 1e-4);
    EXPECT_TRUE(image.wraps_half_turn());
}

TEST(RosiAssembly, TheSecondHalfTurnGivesTheFirstOnesImage) {
    const RosiGeometry g;
    const LmsSweep sweep = LmsSweep::for_geometry(g);
    const BoxRoom room;
    const RosiMount mount;
    const auto first = assemble_rosi_image(cast_lines(room, sweep, mount, 180, 0.0, deg(1), 0.0, 0.0), g, mount);
    const auto second = assemble_rosi_image(cast_lines(room, sweep, mount, 180, kPi, deg(1), 0.0, 0.0), g, mount);
    for (int i = 0; i < first.size(); ++i) {
        ASSERT_TRUE(first.valid(i) && second.valid(i));
        EXPECT_LT((first.point(i) - second.point(i)).norm(), 1e-4) << i;
    }
}

TEST(RosiAssembly, RowsNoLineCameNearAreMissingAndWrongLinesRefused) {
    const RosiGeometry g;
    const LmsSweep sweep = LmsSweep::for_geometry(g);
    // 2.5 deg per line: most rows have no line within a row step.
    const auto lines = cast_lines(BoxRoom{}, sweep, RosiMount{}, 80, 0.0, deg(2.5), 0.0, 0.0);
    RosiAssemblyReport report;
    const DepthImage image = assemble_rosi_image(lines, g, RosiMount{}, &report);
    EXPECT_GT(report.rows_missing, 0);
    EXPECT_EQ(report.rows_missing + report.lines_used, 180);
    EXPECT_EQ(image.count(PointStatus::Valid), report.lines_used * image.cols);
    std::vector<RosiLine> bad(1);
    bad[0].range_m.assign(181, 1.0f);
    bad[0].axis_rad.assign(181, 0.0);
    EXPECT_THROW(assemble_rosi_image(bad, g, RosiMount{}), std::invalid_argument);
}

TEST(RosiCalibration, ARoomCornerGivesBackTheMountErrors) {
    const RosiGeometry g;
    const LmsSweep sweep = LmsSweep::for_geometry(g);
    RosiMount truth;
    truth.alpha_zero_rad = deg(0.35), truth.tilt_rad = deg(-0.5), truth.offset_x_m = 0.012, truth.offset_y_m = 0.02;
    // A full turn and a bit, 1 deg per line, 5 mm of range noise.
    const auto lines = cast_lines(BoxRoom{}, sweep, truth, 370, deg(3), deg(1), deg(0.5), 0.005);
    const RosiCalibration c = calibrate_rosi_mount(lines, sweep, RosiMount{});
    ASSERT_EQ(c.outcome, RosiCalibrationOutcome::Calibrated);
    EXPECT_GE(c.planes, 3);
    EXPECT_NEAR(c.mount.alpha_zero_rad, truth.alpha_zero_rad, deg(0.03));
    EXPECT_NEAR(c.mount.tilt_rad, truth.tilt_rad, deg(0.03));
    EXPECT_NEAR(c.mount.offset_x_m, truth.offset_x_m, 0.002);
    EXPECT_NEAR(c.mount.offset_y_m, truth.offset_y_m, 0.002);
    // The planes are as thin as the noise after, several times thicker before.
    EXPECT_LT(c.rms_after_m, 0.0055);
    EXPECT_GT(c.rms_before_m, 2.0 * c.rms_after_m);
    // Half a turn cannot see the errors; a view of no planes cannot separate them.
    const std::vector<RosiLine> half(lines.begin(), lines.begin() + 180);
    EXPECT_EQ(calibrate_rosi_mount(half, sweep, RosiMount{}).outcome, RosiCalibrationOutcome::NotAFullTurn);
    std::vector<RosiLine> none = lines;
    for (RosiLine& l : none) l.range_m.assign(l.range_m.size(), std::numeric_limits<float>::quiet_NaN());
    EXPECT_EQ(calibrate_rosi_mount(none, sweep, RosiMount{}).outcome, RosiCalibrationOutcome::TooFewPlanes);
}

}  // namespace
}  // namespace nbv
