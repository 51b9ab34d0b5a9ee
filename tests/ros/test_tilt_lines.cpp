// A tilting unit's lines (drivers/ros/src/tilt_lines.hpp, rosi_frames.hpp), on their own: a level
// scan plane nodding about the robot's y in front of a wall, and a plane spun about the vertical.
#include "tilt_lines.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rosi_frames.hpp"

namespace nbv::drivers {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// A level laser (x forward, z up) 0.8 m up, pitched by `pitch_rad` about the robot's y.
Eigen::Isometry3d nodded(double pitch_rad) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.1, 0.0, 0.8);
    return T;
}

/// A line of 181 values (-90 .. +90 deg) from the laser pitched from `p0` to `p1` over it, each
/// value's range to the wall x = 3 m (no echo where it would not reach it within 8 m).
sensor_msgs::LaserScan wall_line(double t_s, double p0, double p1) {
    sensor_msgs::LaserScan m;
    m.header.stamp = ros::Time(t_s);
    m.angle_min = static_cast<float>(-90 * kDeg), m.angle_increment = static_cast<float>(kDeg);
    m.time_increment = 1e-4f, m.range_min = 0.1f, m.range_max = 8.0f;
    for (int j = 0; j <= 180; ++j) {
        const double b = m.angle_min + j * static_cast<double>(m.angle_increment), p = p0 + (p1 - p0) * j / 180.0;
        const Eigen::Vector3d d = Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(std::cos(b), std::sin(b), 0.0);
        const double r = d.x() > 1e-6 ? (3.0 - 0.1) / d.x() : 1e9;
        m.ranges.push_back(r <= 8.0 ? static_cast<float>(r) : std::numeric_limits<float>::infinity());
        m.intensities.push_back(0.5f);
    }
    return m;
}

TEST(TiltLines, TheUnitsMotionTellsARosiFromATiltingUnit) {
    const std::optional<UnitMotion> nod = unit_motion(nodded(0.0), nodded(5 * kDeg));
    ASSERT_TRUE(nod);
    EXPECT_FALSE(nod->about_beam);
    EXPECT_NEAR(std::abs(nod->axis.y()), 1.0, 1e-9);
    EXPECT_NEAR(nod->angle_rad, 5 * kDeg, 1e-9);
    // Turned about its own x (the middle beam): a RoSi.
    Eigen::Isometry3d turned = nodded(0.0);
    turned.linear() = turned.linear() * Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const std::optional<UnitMotion> rosi = unit_motion(nodded(0.0), turned);
    ASSERT_TRUE(rosi);
    EXPECT_TRUE(rosi->about_beam);
    EXPECT_FALSE(unit_motion(nodded(0.0), nodded(0.5 * kDeg)));  // too little to tell
    // The nodding unit's scanner frame looks forward, level, from the laser; x up.
    EXPECT_TRUE(nod->axis_point.isApprox(Eigen::Vector3d(0.1, 0.0, 0.8), 1e-6));
    const std::optional<Eigen::Isometry3d> frame = tilt_scanner_frame(*nod, nodded(20 * kDeg));
    ASSERT_TRUE(frame);
    EXPECT_TRUE(frame->linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-9));
    EXPECT_TRUE(frame->linear().col(0).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
    EXPECT_TRUE(frame->translation().isApprox(Eigen::Vector3d(0.1, 0.0, 0.8), 1e-9));
}

TEST(TiltLines, ANoddingUnitsImageIsOneWholeStrokeOfItsLines) {
    const double amplitude = 40 * kDeg, period_s = 4.0, line_s = 1.0 / 75.0;
    const auto pitch = [&](double t) { return amplitude * std::sin(2 * M_PI * t / period_s); };
    const Eigen::Isometry3d scanner = *tilt_scanner_frame(*unit_motion(nodded(0.0), nodded(0.1)), nodded(0.0));
    TiltSweep sweep(scanner, Eigen::Vector3d::UnitY(), nodded(0.0), 0.5 * kDeg);
    // Asked for part way up a stroke: that stroke is left, the next one (from the top down) taken.
    int lines = 0;
    double done_s = 0.0;
    for (double t = 0.3; t < 10.0; t += line_s) {
        const double t1 = t + 180e-4;
        if (sweep.add(wall_line(t, pitch(t), pitch(t1)), nodded(pitch(t)), nodded(pitch(t1)))) {
            done_s = t;
            break;
        }
        ++lines;
    }
    // The top at t = 1 s, the bottom at 3 s: the image is the 2 s between, 150 lines.
    EXPECT_NEAR(done_s, 3.0, 0.1);
    EXPECT_NEAR(sweep.lines(), 150, 8);
    CloudImageReport report;
    const DepthImage image = sweep.image(RosiGeometry{}, &report);
    EXPECT_GT(report.cells, 10000);
    int valid = 0;
    double worst_m = 0.0;
    const Eigen::Isometry3d T_robot_scanner = scanner;
    for (int i = 0; i < image.size(); ++i) {
        if (!image.valid(i)) continue;
        ++valid;
        worst_m = std::max(worst_m, std::abs((T_robot_scanner * image.point(i).cast<double>()).x() - 3.0));
    }
    EXPECT_EQ(valid, report.cells);
    EXPECT_LT(worst_m, 1e-3);  // every point on the wall
    // The plane's travel: 40 deg down to 40 deg up seen on the wall.
    double low = 1e9, high = -1e9;
    for (int i = 0; i < image.size(); ++i) {
        if (!image.valid(i)) continue;
        const Eigen::Vector3d p = T_robot_scanner * image.point(i).cast<double>();
        if (std::abs(p.y()) < 0.05) low = std::min(low, p.z()), high = std::max(high, p.z());
    }
    EXPECT_NEAR(low, 0.8 - 2.9 * std::tan(amplitude), 0.1);
    EXPECT_NEAR(high, 0.8 + 2.9 * std::tan(amplitude), 0.1);
}

TEST(TiltLines, ASpinningUnitsImageIsAHalfTurn) {
    // A plane standing upright (its lines from down to up across x), spun about the vertical.
    const auto spun = [](double yaw) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())).toRotationMatrix();
        return T;
    };
    const std::optional<UnitMotion> motion = unit_motion(spun(0.0), spun(0.1));
    ASSERT_TRUE(motion);
    EXPECT_FALSE(motion->about_beam);
    const Eigen::Isometry3d scanner = *tilt_scanner_frame(*motion, spun(0.0));
    TiltSweep sweep(scanner, motion->axis, spun(0.0), 0.5 * kDeg);
    sensor_msgs::LaserScan line;
    line.angle_min = static_cast<float>(-90 * kDeg), line.angle_increment = static_cast<float>(kDeg);
    line.range_min = 0.1f, line.range_max = 8.0f;
    line.ranges.assign(181, 2.0f);
    int taken = 0;
    for (int k = 0; k < 400; ++k, ++taken) {
        const double yaw = k * 0.5 * kDeg;
        if (sweep.add(line, spun(yaw), spun(yaw + 0.25 * kDeg))) break;
    }
    EXPECT_NEAR(taken, 361, 2);  // 180 deg at 0.5 deg a line
}

}  // namespace
}  // namespace nbv::drivers
