#include <cmath>
#include <sstream>

#include "nbv/engine/math/random.hpp"
#include "sim_state.hpp"

namespace nbv::drivers {

// Odometry model: the robot moves as commanded; the wheels report the motion with a distance
// error (sigma proportional to the distance), a heading drift (sigma per metre driven) and a
// turn error (sigma proportional to the angle). Each motion draws from its own seeded stream.
// With SimulationConfig::pace a motion takes its time, and an interrupt stops it part way.

std::optional<MotionResult> SimulatedBase::failure() {
    MotionResult result;
    if (s_.interrupted) {
        result.status = DeviceStatus::Interrupted;
        result.reason = "interrupted before the motion began";
        return result;
    }
    const SimFault* fault = SimulatedRobot::State::fault_at(s_.config.base.faults, s_.motions);
    if (!fault) return std::nullopt;
    ++s_.motions;
    result.status = fault->status;
    result.reason = std::string("the base: ") + to_string(fault->status) + " (simulated fault)";
    return result;
}

MotionResult SimulatedBase::rotate(double angle_rad) {
    if (std::optional<MotionResult> failed = failure()) return *failed;
    const SimBaseConfig& cfg = s_.config.base;
    const double done = s_.pass(std::abs(angle_rad) / cfg.max_turn_rate_rad_s);
    const double angle = angle_rad * done;
    Rng rng(s_.config.seed, stream_id(RandomStream::Base, s_.motions++, 0));
    s_.true_pose.yaw_rad = wrap_angle(s_.true_pose.yaw_rad + angle);
    const double reported = angle + rng.normal() * cfg.turn_noise * std::abs(angle);
    s_.odometry.yaw_rad = wrap_angle(s_.odometry.yaw_rad + reported);
    MotionResult result{true, "", std::abs(angle) / cfg.max_turn_rate_rad_s};
    s_.clock_s += result.duration_s;
    if (done < 1.0) {
        result.completed = false;
        result.status = DeviceStatus::Interrupted;
        std::ostringstream reason;
        reason << "interrupted after " << rad_to_deg(std::abs(angle)) << " deg of " << rad_to_deg(std::abs(angle_rad));
        result.reason = reason.str();
    }
    return result;
}

MotionResult SimulatedBase::translate(double distance_m) {
    if (std::optional<MotionResult> failed = failure()) return *failed;
    const SimBaseConfig& cfg = s_.config.base;
    const double radius = s_.robot.footprint_radius_m;
    const Eigen::Vector2d start = s_.true_pose.translation();
    const Eigen::Vector2d heading(std::cos(s_.true_pose.yaw_rad), std::sin(s_.true_pose.yaw_rad));
    const int steps = static_cast<int>(std::ceil(std::abs(distance_m) / cfg.collision_step_m));
    double safe = 0.0;  // the last checked distance with the footprint clear
    std::optional<double> blocked;  // the first checked distance where it is not
    for (int k = 1; k <= steps && !blocked; ++k) {
        const double d = distance_m * k / steps;
        if (s_.obstacles.exact_clearance_m(start + d * heading) < radius) blocked = d;
        else safe = d;
    }
    const double go = !blocked ? distance_m : cfg.stops_at_contact ? safe : 0.0;
    const double done = s_.pass(std::abs(go) / cfg.max_speed_mps);
    if (done < 1.0) {
        MotionResult result = move(go * done);
        result.completed = false;
        result.status = DeviceStatus::Interrupted;
        std::ostringstream reason;
        reason << "interrupted after " << std::abs(go * done) << " m of " << std::abs(distance_m) << " m";
        result.reason = reason.str();
        return result;
    }
    if (!blocked) return move(distance_m);
    const double d = *blocked;
    // Only what the base itself senses: distances, not where it stands in the world.
    std::ostringstream reason;
    reason << "refused: the robot would hit an obstacle after " << std::abs(d) << " m of " << std::abs(distance_m)
           << " m";
    if (go != 0.0) reason << "; it stopped after " << std::abs(go) << " m";
    // The contact's direction: towards the obstacle nearest to the blocked position, the one the
    // footprint touches (a bumper ring's contact point; within the radius, as the test above
    // found it). The clearance's gradient is no guide there: between a door's jambs it points to
    // either side.
    const Eigen::Vector2d p = start + d * heading;
    const std::optional<Eigen::Vector2d> touched = s_.obstacles.nearest_obstacle(p, radius);
    const Eigen::Vector2d down = touched ? Eigen::Vector2d(*touched - p) : Eigen::Vector2d::Zero();
    MotionResult result = move(go);  // straight on: the heading stays
    result.completed = false;
    result.reason = reason.str();
    result.blocked_after_m = std::abs(d);
    // (A backward motion's contact lies behind: the bearing is relative to the heading.)
    if (down.norm() > 1e-9) result.contact_bearing_rad = wrap_angle(std::atan2(down.y(), down.x()) - s_.true_pose.yaw_rad);
    else if (distance_m < 0) result.contact_bearing_rad = M_PI;
    return result;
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
