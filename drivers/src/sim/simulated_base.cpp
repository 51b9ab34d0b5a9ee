#include <cmath>
#include <sstream>

#include "nbv/engine/math/random.hpp"
#include "sim_state.hpp"

namespace nbv::drivers {

// Odometry model: the robot moves as commanded; the wheels report the motion with a distance
// error (sigma proportional to the distance), a heading drift (sigma per metre driven) and a
// turn error (sigma proportional to the angle). Each motion draws from its own seeded stream.

MotionResult SimulatedBase::rotate(double angle_rad) {
    const SimBaseConfig& cfg = s_.config.base;
    Rng rng(s_.config.seed, stream_id(RandomStream::Base, s_.motions++, 0));
    s_.true_pose.yaw_rad = wrap_angle(s_.true_pose.yaw_rad + angle_rad);
    const double reported = angle_rad + rng.normal() * cfg.turn_noise * std::abs(angle_rad);
    s_.odometry.yaw_rad = wrap_angle(s_.odometry.yaw_rad + reported);
    MotionResult result{true, "", std::abs(angle_rad) / cfg.max_turn_rate_rad_s};
    s_.clock_s += result.duration_s;
    return result;
}

MotionResult SimulatedBase::translate(double distance_m) {
    const SimBaseConfig& cfg = s_.config.base;
    const double radius = s_.robot.footprint_radius_m;
    const Eigen::Vector2d start = s_.true_pose.translation();
    const Eigen::Vector2d heading(std::cos(s_.true_pose.yaw_rad), std::sin(s_.true_pose.yaw_rad));
    const int steps = static_cast<int>(std::ceil(std::abs(distance_m) / cfg.collision_step_m));
    double safe = 0.0;  // the last checked distance with the footprint clear
    for (int k = 1; k <= steps; ++k) {
        const double d = distance_m * k / steps;
        const Eigen::Vector2d p = start + d * heading;
        if (s_.obstacles.exact_clearance_m(p) < radius) {
            const double moved = cfg.stops_at_contact ? safe : 0.0;
            // Only what the base itself senses: distances, not where it stands in the world.
            std::ostringstream reason;
            reason << "refused: the robot would hit an obstacle after " << std::abs(d) << " m of "
                   << std::abs(distance_m) << " m";
            if (moved != 0.0) reason << "; it stopped after " << std::abs(moved) << " m";
            // The contact's direction: towards the obstacle nearest to the blocked position, the
            // one the footprint touches (a bumper ring's contact point; within the radius, as the
            // test above found it). The clearance's gradient is no guide there: between a door's
            // jambs it points to either side.
            const std::optional<Eigen::Vector2d> touched = s_.obstacles.nearest_obstacle(p, radius);
            const Eigen::Vector2d down = touched ? Eigen::Vector2d(*touched - p) : Eigen::Vector2d::Zero();
            MotionResult result = move(moved);  // straight on: the heading stays
            result.completed = false;
            result.reason = reason.str();
            result.blocked_after_m = std::abs(d);
            // (A backward motion's contact lies behind: the bearing is relative to the heading.)
            if (down.norm() > 1e-9) result.contact_bearing_rad = wrap_angle(std::atan2(down.y(), down.x()) - s_.true_pose.yaw_rad);
            else if (distance_m < 0) result.contact_bearing_rad = M_PI;
            return result;
        }
        safe = d;
    }
    return move(distance_m);
}

MotionResult SimulatedBase::move(double distance_m) {
    const SimBaseConfig& cfg = s_.config.base;
    if (distance_m == 0.0) return {true, "", 0.0, 0.0};
    const Eigen::Vector2d heading(std::cos(s_.true_pose.yaw_rad), std::sin(s_.true_pose.yaw_rad));
    Rng rng(s_.config.seed, stream_id(RandomStream::Base, s_.motions++, 0));
    s_.true_pose.x_m += distance_m * heading.x();
    s_.true_pose.y_m += distance_m * heading.y();
    const double length = std::abs(distance_m);
    const double reported = distance_m * (1.0 + rng.normal() * cfg.distance_noise_per_m);
    const double drift = rng.normal() * cfg.heading_drift_rad_per_m * length;
    // The drift acts along the way: half of it bends this motion, all of it stays in the heading.
    const double yaw_mid = s_.odometry.yaw_rad + 0.5 * drift;
    s_.odometry.x_m += reported * std::cos(yaw_mid);
    s_.odometry.y_m += reported * std::sin(yaw_mid);
    s_.odometry.yaw_rad = wrap_angle(s_.odometry.yaw_rad + drift);
    MotionResult result{true, "", length / cfg.max_speed_mps, length};
    s_.clock_s += result.duration_s;
    return result;
}

}  // namespace nbv::drivers
