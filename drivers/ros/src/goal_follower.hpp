#pragma once
// How the simulated ROS robot reaches a navigation goal (a pose in its odom frame, from
// move_base_simple/goal), as a plain differential base does without a planner: a turn to face the
// goal (or to put it straight behind, where it lies behind and faces the robot's way: a drive
// back), a straight drive to it, and a turn to its heading. Each tick does one of the three, never
// two at once, so the odometry drifts per motion as the velocity-driven base's does. Pure: no ROS.
#include "nbv/engine/math/pose2.hpp"

namespace nbv::drivers {

struct GoalFollowerLimits {
    double max_speed_mps = 1.0;
    double max_turn_rate_rad_s = 1.5708;
    double min_speed_mps = 0.03;       ///< commanded at least until there
    double min_turn_rate_rad_s = 0.05;
    double slow_down_s = 0.5;          ///< the speed falls off in proportion within this time of the goal
    double tolerance_m = 0.005;        ///< there within this distance ...
    double tolerance_rad = 0.003;      ///< ... and this heading
};

struct GoalCommand {
    double v_mps = 0.0;
    double w_rad_s = 0.0;
    bool arrived = false;  ///< at the goal: nothing more to command
};

class GoalFollower {
public:
    GoalFollower(const Pose2& goal, const GoalFollowerLimits& limits) : goal_(goal), limits_(limits) {}

    /// The command for the next `dt_s` from `at` (the robot's odometry pose, in the goal's frame).
    GoalCommand step(const Pose2& at, double dt_s);
    const Pose2& goal() const { return goal_; }

private:
    enum class Phase { Face, Drive, Align };
    /// A turn rate toward an angle `error_rad` away, none beyond it within `dt_s`.
    double turn_toward(double error_rad, double dt_s) const;

    Pose2 goal_;
    GoalFollowerLimits limits_;
    Phase phase_ = Phase::Face;
    double direction_ = 1.0;  ///< +1 forward, -1 backward
};

}  // namespace nbv::drivers
