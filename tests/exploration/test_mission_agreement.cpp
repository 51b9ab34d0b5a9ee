// Two images that agree outvote the estimate. In the built-in building's mission the wheels slip
// on the first drive of a metre or more: the base counts 0.5 m less than it drove, far beyond the
// odometry's covariance. The next images register where the robot is and are refused (a
// correction the odometry makes improbable). The first two of them are a ring's, taken at one
// stop: one view twice, whose ambiguities (a structure that repeats) would mislead both alike, so
// they do not count as two witnesses. The next stop's image agrees with the ring's last through
// the odometry between them, so both are taken, the ring's images are registered again from the
// correction, and the estimate follows them. A lone refused image would leave the estimate where
// it was, and every later image would meet the same bound: without the agreement, images 3-6 of
// this mission are flagged, 0.43-0.50 m off (suite world 26, seed 1: 16 images unregistered, 16.6%
// of the model beyond 10 cm).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

/// The simulated base whose odometry loses `slip_m` along the heading on its first translation
/// of at least a metre (the wheels spun): from then on the reading lies that far behind.
class SlippingBase : public MobileBase {
public:
    SlippingBase(MobileBase& base, double slip_m) : base_(base), slip_m_(slip_m) {}
    MotionResult rotate(double angle_rad) override { return base_.rotate(angle_rad); }
    MotionResult translate(double distance_m) override {
        const MotionResult r = base_.translate(distance_m);
        if (!slipped_ && r.completed && distance_m >= 1.0) {
            const double heading = base_.odometry().yaw_rad;
            offset_ = -slip_m_ * Eigen::Vector2d(std::cos(heading), std::sin(heading));
            slipped_ = true;
        }
        return r;
    }
    Pose2 odometry() const override {
        Pose2 o = base_.odometry();
        o.x_m += offset_.x(), o.y_m += offset_.y();
        return o;
    }
    double time_s() const override { return base_.time_s(); }
    void interrupt() override { base_.interrupt(); }
    bool slipped() const { return slipped_; }

private:
    MobileBase& base_;
    double slip_m_;
    bool slipped_ = false;
    Eigen::Vector2d offset_ = Eigen::Vector2d::Zero();
};

TEST(MissionAgreement, TwoImagesThatAgreeOutvoteAnEstimateTheOdometryLeftFarOff) {
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const RobotDescription robot;
    drivers::SimulatedRobot sim(world, {4.6, 4.0, 0.0}, robot);
    SlippingBase base(sim.base(), 0.5);
    MissionParams params;
    params.max_scans = 7;
    params.grid.floor_z_m = world.floor_z();
    NbvPlanner planner;
    Mission mission(sim.scanner(), sim.camera(), base, robot, planner, params);
    std::vector<Eigen::Isometry3d> truth;
    std::vector<Eigen::Vector2d> stood;
    mission.on_image([&](const TakenImage&) {
        truth.push_back(sim.true_pose().to_isometry(world.floor_z()) * robot.T_robot_scanner);
        stood.push_back(sim.true_pose().translation());
    });
    mission.run();
    ASSERT_TRUE(base.slipped());

    std::string agreement;
    for (const LogEntry& e : mission.log()) {
        if (e.event == MissionEvent::Relocalise && e.text.find(" agree ") != std::string::npos) agreement = e.text;
    }
    std::printf("%s\n", agreement.c_str());
    ASSERT_FALSE(agreement.empty()) << "no two images outvoted the estimate";
    // Two witnesses, not one view twice: the two stood at different stops (the images right
    // after the slip are a ring's, at one stop; they are refused and wait for the next stop's).
    const int a = std::stoi(agreement.substr(4, 3)), b = std::stoi(agreement.substr(agreement.find(" and scan") + 9, 3));
    EXPECT_GT((stood.at(a) - stood.at(b)).norm(), 0.1) << agreement;
    double worst_m = 0.0;
    int unregistered = 0;
    for (std::size_t i = 0; i < mission.map().size(); ++i) {
        const MappedScan& s = mission.map().scan(static_cast<int>(i));
        const double m = (truth[i].inverse() * s.T_map_scan).translation().norm();
        std::printf("%s %s %.3f m\n", s.name.c_str(), s.registered ? "registered" : "flagged", m);
        worst_m = std::max(worst_m, m);
        unregistered += s.registered ? 0 : 1;
    }
    EXPECT_EQ(unregistered, 0);
    EXPECT_LT(worst_m, 0.05);
    // The estimate went on from the images: the robot stands where the mission believes.
    const Pose2 believed = mission.pose(), actual = sim.true_pose();
    EXPECT_LT((believed.translation() - actual.translation()).norm(), 0.05);
}

}  // namespace
}  // namespace nbv
