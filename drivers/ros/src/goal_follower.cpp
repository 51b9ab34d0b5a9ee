#include "goal_follower.hpp"

#include <algorithm>
#include <cmath>

#include "nbv/engine/math/angles.hpp"

namespace nbv::drivers {

double GoalFollower::turn_toward(double error_rad, double dt_s) const {
    const double rate = std::clamp(std::abs(error_rad) / limits_.slow_down_s, limits_.min_turn_rate_rad_s,
                                   limits_.max_turn_rate_rad_s);
    return std::copysign(std::min(rate, std::abs(error_rad) / dt_s), error_rad);
}

GoalCommand GoalFollower::step(const Pose2& at, double dt_s) {
    GoalCommand out;
    const Eigen::Vector2d to_goal = goal_.translation() - at.translation();
    if (phase_ == Phase::Face) {
        if (to_goal.norm() <= limits_.tolerance_m) {
            phase_ = Phase::Align;
        } else {
            double bearing = wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - at.yaw_rad);
            // Behind and facing the robot's way: back up to it rather than turn twice.
            const bool behind = std::abs(bearing) > 0.5 * M_PI;
            direction_ = behind && std::abs(wrap_angle(goal_.yaw_rad - at.yaw_rad)) < 0.5 * M_PI ? -1.0 : 1.0;
            if (direction_ < 0) bearing = wrap_angle(bearing + M_PI);
            // Faced so that the drive passes the goal within the tolerance.
            if (std::abs(bearing) > std::min(limits_.tolerance_rad, std::atan(limits_.tolerance_m / to_goal.norm()))) {
                out.w_rad_s = turn_toward(bearing, dt_s);
                return out;
            }
            phase_ = Phase::Drive;
        }
    }
    if (phase_ == Phase::Drive) {
        // What is left along the way the robot drives (it passed the goal where this is negative).
        const Eigen::Vector2d way = direction_ * Eigen::Vector2d(std::cos(at.yaw_rad), std::sin(at.yaw_rad));
        const double left = to_goal.dot(way);
        if (left > limits_.tolerance_m) {
            const double speed = std::clamp(left / limits_.slow_down_s, limits_.min_speed_mps, limits_.max_speed_mps);
            out.v_mps = direction_ * std::min(speed, left / dt_s);
            return out;
        }
        phase_ = Phase::Align;
    }
    const double error = wrap_angle(goal_.yaw_rad - at.yaw_rad);
    if (std::abs(error) <= limits_.tolerance_rad) {
        out.arrived = true;
        return out;
    }
    out.w_rad_s = turn_toward(error, dt_s);
    return out;
}

}  // namespace nbv::drivers
