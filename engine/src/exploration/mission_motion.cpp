// The mission's motions: turns, drives along a plan (with stops for an image where the odometry
// has drifted too far, and before a door), and what a refused motion leaves (a bump in the grid,
// a step back).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "nbv/engine/exploration/mission.hpp"
#include "fixed_text.hpp"

namespace nbv {

bool Mission::turn_to(double yaw, Outcome& outcome) {
    const double turn = wrap_angle(yaw - commanded_.yaw_rad);
    if (std::abs(turn) < 1e-9) return true;
    const MotionResult r = command_base([&] { return base_.rotate(turn); });
    if (!r.completed) {
        if (r.status == DeviceStatus::Ok) ++refused_motions_;
        outcome.failure = r.reason;
        return false;
    }
    commanded_.yaw_rad = wrap_angle(yaw);
    localizer_.turned(turn);
    return true;
}

bool Mission::drive(const std::vector<Eigen::Vector2d>& waypoints, double final_yaw, Outcome& outcome,
                    bool precise_last) {
    commanded_ = pose();
    bool stops = true;  // until a stop's image fails to register (no image every few metres then)
    bool door_image = precise_last;  // one at most
    // An image where the robot stands, to drive on from its registered pose; logged after `why`.
    const auto stop_for_image = [&](const std::string& why, const std::string& if_unregistered) {
        double unreflected = 0.0;
        const int index = take_image(unreflected);
        if (index < 0) return false;  // no image: the mission has ended
        const bool registered = map_.scan(index).registered;
        log(MissionEvent::Relocalise, why + map_.scan(index).name + (registered ? "" : if_unregistered));
        commanded_ = pose();
        return registered;
    };
    for (std::size_t k = 1; k < waypoints.size(); ++k) {
        const Eigen::Vector2d delta = waypoints[k] - commanded_.translation();
        const double distance = delta.norm();
        if (distance < 1e-3) continue;
        if (!turn_to(std::atan2(delta.y(), delta.x()), outcome)) return false;
        if (door_image && k + 1 == waypoints.size() && localizer_.needs_door_image() && images_left()) {
            // Facing the door: the image sees this side's wall and through it.
            door_image = false;
            std::ostringstream why;
            why.setf(std::ios::fixed);
            why.precision(1);
            why << "before the door, the position " << 100.0 * localizer_.position_sigma_m() << " cm uncertain: ";
            stop_for_image(why.str(), " (not registered)");
            if (finished()) return false;
            --k;  // the door's leg from the new estimate
            continue;
        }
        // Far enough for the heading to drift past the bound: up to there, an image, and on
        // from the corrected estimate.
        const double reach = stops ? localizer_.relocalise_reach_m() : std::numeric_limits<double>::infinity();
        const double step = distance > reach + localizer_.params().relocalise_min_step_m ? reach : distance;
        const MotionResult r = command_base([&] { return base_.translate(step); });
        // A refused (or interrupted) translation may have driven part of the way, up to where
        // the base stopped.
        const double moved = r.completed ? step : std::clamp(r.moved_m, 0.0, step);
        record_drive(delta / distance, moved);
        if (!r.completed) {
            outcome.failure = r.reason;
            if (r.status != DeviceStatus::Ok) return false;  // the mission has ended
            ++refused_motions_;
            // Only a contact right ahead of where it stopped is a sensed obstacle (a bumper's or
            // a safety field's reach), not a collision a base foresaw metres ahead.
            const double ahead = r.blocked_after_m - moved;
            if (r.blocked_after_m >= 0 && ahead <= params_.bump_reach_m) refused_contact_ = Contact{ahead, r.contact_bearing_rad};
            return false;
        }
        if (step < distance) {
            if (images_left()) {
                std::ostringstream why;
                why.setf(std::ios::fixed);
                why.precision(2);
                why << "on the way, after " << step << " m of a " << distance << " m drive: ";
                stops = stop_for_image(why.str(), " (not registered: no more stops on this drive)");
                if (finished()) return false;
            } else {
                stops = false;
                commanded_ = pose();
            }
            --k;  // the same waypoint again, from the new estimate
            continue;
        }
        commanded_.x_m = waypoints[k].x(), commanded_.y_m = waypoints[k].y();
    }
    return turn_to(final_yaw, outcome);
}

void Mission::record_drive(const Eigen::Vector2d& direction, double moved_m) {
    if (!(moved_m > 0.0)) return;
    path_length_m_ += moved_m;
    localizer_.drove(commanded_.yaw_rad, moved_m);
    // Where the robot believes it drove (its estimate may have drifted since the last image).
    const Pose2 now = pose();
    grid_.add_driven_segment(commanded_.translation(), now.translation());
    commanded_.x_m += moved_m * direction.x(), commanded_.y_m += moved_m * direction.y();
}

void Mission::mark_refusal(const Contact& sensed) {
    // The centre could not reach `blocked`: something lies within the footprint's radius of it,
    // in the sensed contact's direction. Half a cell short of the radius, so that `blocked`
    // itself is blocked in the grid too.
    const Pose2 now = pose();
    const Eigen::Vector2d ahead(std::cos(now.yaw_rad), std::sin(now.yaw_rad));
    const double contact_yaw = now.yaw_rad + sensed.bearing_rad;
    const Eigen::Vector2d contact(std::cos(contact_yaw), std::sin(contact_yaw));
    const GridConfig& g = grid_.grid().config();
    const Eigen::Vector2d blocked = now.translation() + sensed.ahead_m * ahead;
    const Eigen::Vector2d touched = blocked + (g.robot_radius_m - 0.5 * g.cell_m) * contact;
    grid_.add_bump(touched);
    std::ostringstream text;
    text << "the base sensed an obstacle at (" << touched.x() << ", " << touched.y() << "); marked in the grid";
    log(MissionEvent::Bump, text.str());
}

void Mission::back_off(const Contact& contact) {
    const Pose2 now = pose();
    const double away = wrap_angle(now.yaw_rad + contact.bearing_rad + M_PI);
    const Eigen::Vector2d to = now.translation() + params_.back_off_m * Eigen::Vector2d(std::cos(away), std::sin(away));
    refused_contact_.reset();
    Outcome moved;
    const bool done = drive({now.translation(), to}, away, moved);
    std::ostringstream text;
    text << "backed off " << fixed(100.0 * params_.back_off_m, 1) << " cm from the contact"
         << (done ? "" : " (" + moved.failure + ")");
    log(MissionEvent::BackOff, text.str());
    if (!done && params_.mark_refusals && refused_contact_) mark_refusal(*refused_contact_);
    refused_contact_.reset();
}

}  // namespace nbv
