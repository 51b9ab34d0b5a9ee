#include "nbv/engine/exploration/mission.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "nbv/engine/planning/grid_path.hpp"

namespace nbv {
namespace {

std::string image_name(std::size_t index) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "scan%03zu", index);
    return buffer;
}

/// The grid's robot fields are the robot's.
MissionParams for_robot(MissionParams params, const RobotDescription& robot) {
    params.grid.robot_radius_m = robot.footprint_radius_m;
    params.grid.platform_height_m = robot.height_m;
    params.grid.low_obstacle_min_m = robot.step_height_m;
    return params;
}

}  // namespace

Pose2 robot_pose_from_scan(const Eigen::Isometry3d& T_map_scan, const RobotDescription& robot) {
    const Eigen::Isometry3d T_map_robot = T_map_scan * robot.T_robot_scanner.inverse();
    const Eigen::Vector3d forward = T_map_robot.linear().col(0);
    return {T_map_robot.translation().x(), T_map_robot.translation().y(), std::atan2(forward.y(), forward.x())};
}

Mission::Mission(DepthScanner& scanner, Camera& camera, MobileBase& base, RobotDescription robot,
                 ExplorationPlanner& planner, MissionParams params)
    : scanner_(scanner),
      camera_(camera),
      base_(base),
      robot_(std::move(robot)),
      planner_(planner),
      params_(for_robot(std::move(params), robot_)),
      map_(params_.map),
      grid_(params_.grid, robot_.T_robot_scanner.inverse()),
      anchor_(base.odometry()),
      odometry_at_anchor_(base.odometry()),
      commanded_(base.odometry()),
      uncertainty_(robot_.odometry) {
    if (params_.max_scans < 0 || params_.max_proposals < 1 || !(params_.max_mission_time_s > 0)) {
        throw std::invalid_argument(
            "MissionParams: need max_scans >= 0 (0: no limit), max_proposals >= 1 and max_mission_time_s > 0");
    }
    if (!(params_.correction_sigmas >= 0)) {
        throw std::invalid_argument("MissionParams: correction_sigmas must be >= 0");
    }
    if (!(params_.correction_max_planar_sigmas >= 0)) {
        throw std::invalid_argument("MissionParams: correction_max_planar_sigmas must be >= 0 (0: not checked)");
    }
    if (!(params_.max_tilt_rad > 0)) {
        throw std::invalid_argument("MissionParams: max_tilt_rad must be > 0 (infinity: no check)");
    }
    if (!(params_.back_off_m >= 0)) {
        throw std::invalid_argument("MissionParams: back_off_m must be >= 0");
    }
    if (!(params_.relocalise_heading_sigma_rad >= 0) || !(params_.relocalise_min_step_m > 0)) {
        throw std::invalid_argument(
            "MissionParams: relocalise_heading_sigma_rad must be >= 0 and relocalise_min_step_m > 0");
    }
    if (!(params_.door_position_sigma_m >= 0)) {
        throw std::invalid_argument("MissionParams: door_position_sigma_m must be >= 0 (0: off)");
    }
    if (!(params_.bump_reach_m >= 0)) {
        throw std::invalid_argument("MissionParams: bump_reach_m must be >= 0");
    }
    if (!(params_.look_back_min_drive_m >= 0)) {
        throw std::invalid_argument("MissionParams: look_back_min_drive_m must be >= 0");
    }
}

Pose2 Mission::pose() const { return anchor_ * (odometry_at_anchor_.inverse() * base_.odometry()); }

void Mission::anchor_to(const Eigen::Isometry3d& T_map_scan) {
    anchor_ = robot_pose_from_scan(T_map_scan, robot_);
    odometry_at_anchor_ = base_.odometry();
    driven_since_anchor_m_ = 0.0;
    turned_since_anchor_rad_ = 0.0;
    uncertainty_.reset();
}

void Mission::log(std::string event, std::string text, const Proposal* proposal) {
    LogEntry e;
    e.mission_time_s = base_.time_s();
    e.mode = proposal ? proposal->mode : planner_.mode();
    e.event = std::move(event);
    e.text = std::move(text);
    if (proposal) e.goal = proposal->goal, e.view = proposal->view, e.path_length_m = proposal->path_length_m;
    if (proposal && e.event == "proposal") e.waypoints = proposal->waypoints;
    log_.push_back(std::move(e));
}

void Mission::log_operator(const std::string& text) { log("operator", text); }

const char* to_string(MissionEnd end) {
    switch (end) {
        case MissionEnd::Running: return "running";
        case MissionEnd::Finished: return "finished";
        case MissionEnd::ImageLimit: return "image_limit";
        case MissionEnd::TimeLimit: return "time_limit";
        case MissionEnd::ProposalLimit: return "proposal_limit";
        case MissionEnd::Stopped: return "stopped";
    }
    return "?";
}

void Mission::stop(const std::string& reason) {
    if (finished()) return;
    end_ = MissionEnd::Stopped;
    end_reason_ = reason;
    log("stopped", reason);
}

bool Mission::images_left() const {
    return params_.max_scans == 0 || static_cast<int>(map_.size()) < params_.max_scans;
}

MissionEnd Mission::limit_reached() const {
    if (!images_left()) return MissionEnd::ImageLimit;
    if (mission_time_s() >= params_.max_mission_time_s) return MissionEnd::TimeLimit;
    if (executed_ >= params_.max_proposals) return MissionEnd::ProposalLimit;
    return MissionEnd::Running;
}

bool Mission::stop_at_limit() {
    const MissionEnd limit = limit_reached();
    if (finished() || limit == MissionEnd::Running) return false;
    std::ostringstream why;
    if (limit == MissionEnd::ImageLimit) {
        why << "the image limit (" << params_.max_scans << ") is reached";
    } else if (limit == MissionEnd::TimeLimit) {
        why << "the mission time limit (" << params_.max_mission_time_s / 60.0 << " min) is reached";
    } else {
        why << "the proposal limit (" << params_.max_proposals << ") is reached";
    }
    stop(why.str());
    end_ = limit;
    return true;
}

Proposal Mission::propose() {
    Proposal p = planner_.propose(grid_.grid(), pose());
    log("proposal", p.reason, &p);
    return p;
}

bool Mission::turn_to(double yaw, Outcome& outcome) {
    const double turn = wrap_angle(yaw - commanded_.yaw_rad);
    if (std::abs(turn) < 1e-9) return true;
    const MotionResult r = base_.rotate(turn);
    if (!r.completed) {
        ++refused_motions_;
        outcome.failure = r.reason;
        return false;
    }
    commanded_.yaw_rad = wrap_angle(yaw);
    turned_since_anchor_rad_ += std::abs(turn);
    uncertainty_.rotate(turn);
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
        const bool registered = map_.scan(index).registered;
        log("relocalise", why + map_.scan(index).name + (registered ? "" : if_unregistered));
        commanded_ = pose();
        return registered;
    };
    for (std::size_t k = 1; k < waypoints.size(); ++k) {
        const Eigen::Vector2d delta = waypoints[k] - commanded_.translation();
        const double distance = delta.norm();
        if (distance < 1e-3) continue;
        if (!turn_to(std::atan2(delta.y(), delta.x()), outcome)) return false;
        if (door_image && k + 1 == waypoints.size() && params_.door_position_sigma_m > 0 &&
            uncertainty_.position_sigma_m() > params_.door_position_sigma_m &&
            images_left()) {
            // Facing the door: the image sees this side's wall and through it.
            door_image = false;
            std::ostringstream why;
            why.setf(std::ios::fixed);
            why.precision(1);
            why << "before the door, the position " << 100.0 * uncertainty_.position_sigma_m() << " cm uncertain: ";
            stop_for_image(why.str(), " (not registered)");
            --k;  // the door's leg from the new estimate
            continue;
        }
        // Far enough for the heading to drift past the bound: up to there, an image, and on
        // from the corrected estimate.
        const double reach = stops ? relocalise_reach_m() : std::numeric_limits<double>::infinity();
        const double step = distance > reach + params_.relocalise_min_step_m ? reach : distance;
        const MotionResult r = base_.translate(step);
        // A refused translation may have driven part of the way, up to where the base stopped.
        const double moved = r.completed ? step : std::clamp(r.moved_m, 0.0, step);
        record_drive(delta / distance, moved);
        if (!r.completed) {
            ++refused_motions_;
            outcome.failure = r.reason;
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
    driven_since_anchor_m_ += moved_m;
    uncertainty_.translate(commanded_.yaw_rad, moved_m);
    // Where the robot believes it drove (its estimate may have drifted since the last image).
    const Pose2 now = pose();
    grid_.add_driven_segment(commanded_.translation(), now.translation());
    commanded_.x_m += moved_m * direction.x(), commanded_.y_m += moved_m * direction.y();
}

double Mission::relocalise_reach_m() const {
    const double bound = params_.relocalise_heading_sigma_rad, per_m = robot_.odometry.heading_sigma_rad_per_m;
    if (!(bound > 0) || !(per_m > 0)) return std::numeric_limits<double>::infinity();
    const double sigma = uncertainty_.heading_sigma_rad();
    const double room = bound * bound - sigma * sigma;
    return std::max(params_.relocalise_min_step_m, room > 0 ? std::sqrt(room) / per_m : 0.0);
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
    log("bump", text.str());
}

void Mission::back_off(const Contact& contact) {
    const Pose2 now = pose();
    const double away = wrap_angle(now.yaw_rad + contact.bearing_rad + M_PI);
    const Eigen::Vector2d to = now.translation() + params_.back_off_m * Eigen::Vector2d(std::cos(away), std::sin(away));
    refused_contact_.reset();
    Outcome moved;
    const bool done = drive({now.translation(), to}, away, moved);
    std::ostringstream text;
    text << "backed off " << 100.0 * params_.back_off_m << " cm from the contact"
         << (done ? "" : " (" + moved.failure + ")");
    log("back off", text.str());
    if (!done && params_.mark_refusals && refused_contact_) mark_refusal(*refused_contact_);
    refused_contact_.reset();
}

int Mission::take_image(double& unreflected_share, bool may_look_back, const CorrectionLimit* limit_override) {
    ProcessedScan scan = process_depth_image(scanner_.acquire(), camera_.capture(), robot_, params_.acquisition);
    unreflected_share = scan.image.size() > 0 ? static_cast<double>(scan.unreflected_beams) / scan.image.size() : 0.0;
    const Eigen::Isometry3d T_map_robot = pose().to_isometry(params_.grid.floor_z_m);
    const Eigen::Isometry3d guess = T_map_robot * robot_.T_robot_scanner;
    CorrectionLimit limit;
    limit.translation_m = params_.correction_base_m + params_.correction_per_m * driven_since_anchor_m_;
    limit.rotation_rad = params_.correction_base_rad + params_.correction_rad_per_m * driven_since_anchor_m_ +
                         params_.correction_rad_per_rad * turned_since_anchor_rad_;
    limit.translation_m = std::max(limit.translation_m, params_.correction_base_m +
                                   params_.correction_sigmas * uncertainty_.position_sigma_m());
    limit.rotation_rad = std::max(limit.rotation_rad, params_.correction_base_rad +
                                  params_.correction_sigmas * uncertainty_.heading_sigma_rad());
    limit.tilt_rad = params_.max_tilt_rad;
    if (params_.correction_max_planar_sigmas > 0) {
        // The robot's (x, y, heading) covariance moved to the scanner ahead of it: a heading
        // error also moves the scanner sideways by the mount's lever arm.
        const Eigen::Vector3d lever = T_map_robot.linear() * robot_.T_robot_scanner.translation();
        Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
        J(0, 2) = -lever.y(), J(1, 2) = lever.x();
        const double base_m = params_.correction_base_m / 3.0, base_rad = params_.correction_base_rad / 3.0;
        limit.planar_covariance = J * uncertainty_.covariance() * J.transpose() +
                                  Eigen::Vector3d(base_m * base_m, base_m * base_m, base_rad * base_rad).asDiagonal().toDenseMatrix();
        limit.max_planar_sigmas = params_.correction_max_planar_sigmas;
    }
    if (limit_override) limit = *limit_override;
    const int index = map_.add_scan(image_name(map_.size()), surfels_from_mesh(scan.mesh), guess, limit);
    image_path_m_.push_back(path_length_m_);
    const MappedScan& s = map_.scan(index);
    // A failed registration keeps the guess; the next image's bound still counts from the last
    // registered one.
    if (s.registered || index == 0) {
        anchor_to(s.T_map_scan);
    } else {
        // Re-base the estimate on the current odometry without touching the accumulated bound.
        const Pose2 p = pose();
        odometry_at_anchor_ = base_.odometry();
        anchor_ = p;
    }
    std::ostringstream text;
    text << s.name << ": ";
    if (index == 0) {
        text << "defines the map frame";
    } else if (s.registered) {
        const Eigen::Isometry3d correction = guess.inverse() * s.T_map_scan;
        text << "registered against " << s.model_images.size() << " images, rms "
             << 100.0 * s.registration.rms_m << " cm, odometry corrected by "
             << 100.0 * correction.translation().norm() << " cm";
        if (s.free_space.checked > 0) text << ", " << 100.0 * s.free_space.share() << "% in seen-through space";
    } else {
        text << "registration failed (" << s.failure << "); the odometry pose is kept";
    }
    log("image", text.str());
    if (s.registered && index > 0) register_skipped_images(index);
    grid_.update(map_);
    if (on_image_) on_image_({index, s.name, &scan});
    if (may_look_back) look_back(index);
    return index;
}

void Mission::look_back(int index) {
    const MappedScan& s = map_.scan(index);
    if (!params_.look_back_where_unconstrained || index == 0 || !s.registered ||
        s.registration.degenerate_directions == 0 || !images_left() ||
        image_path_m_[index] - image_path_m_[index - 1] < params_.look_back_min_drive_m) {
        return;
    }
    const std::string name = s.name;  // s may move when the next image is added
    const int left_to_odometry = s.registration.degenerate_directions;
    const Eigen::Vector2d from = robot_pose_from_scan(map_.scan(index - 1).T_map_scan, robot_).translation();
    const Eigen::Vector2d here = pose().translation();
    Outcome turned;
    if (!turn_to(std::atan2(from.y() - here.y(), from.x() - here.x()), turned)) {
        log("look back", "not taken after " + name + ": " + turned.failure);
        return;
    }
    commanded_ = pose();
    // The first image's bound: its registration measured nothing along the direction it left,
    // so the position is as uncertain as before it (plus the turn's heading).
    std::optional<CorrectionLimit> limit = s.limit;
    if (limit) {
        const double turn_rad = params_.correction_rad_per_rad * M_PI;
        limit->rotation_rad += turn_rad;
        limit->planar_covariance(2, 2) += turn_rad * turn_rad / 9.0;
    }
    double unreflected = 0.0;
    const int back = take_image(unreflected, /*may_look_back=*/false, limit ? &*limit : nullptr);
    commanded_ = pose();
    const MappedScan& b = map_.scan(back);
    std::ostringstream text;
    text.setf(std::ios::fixed);
    text.precision(1);
    text << b.name << " facing back after " << name << ", which registered with "
         << left_to_odometry << " direction(s) left to the odometry: ";
    if (!b.registered || b.registration.degenerate_directions > 0) {
        text << (b.registered ? "it left one too" : "it did not register") << "; " << name << " kept";
        log("look back", text.str());
        return;
    }
    Eigen::Vector3d shift = b.T_map_scan.translation() - b.T_map_scan_guess.translation();
    shift.z() = 0.0;
    std::vector<Eigen::Isometry3d> poses = map_.poses();
    poses[index].translation() += shift;
    map_.set_poses(poses);
    grid_.update(map_);
    text << name << " moved with its correction, " << 100.0 * shift.norm() << " cm";
    log("look back", text.str());
}

void Mission::register_skipped_images(int index) {
    const int last = map_.last_registered_before(index);
    const double span = image_path_m_[index] - image_path_m_[last];
    const auto share = [&](int i) { return span > 1e-6 ? (image_path_m_[i] - image_path_m_[last]) / span : 1.0; };
    for (const ScanMap::SecondTry& t : map_.retry_skipped(index, share)) {
        const MappedScan& s = map_.scan(t.index);
        std::ostringstream text;
        text << s.name << ": ";
        if (t.registered) {
            text << "registered on a second try, after " << map_.scan(index).name << ", moved "
                 << 100.0 * t.moved_m << " cm";
        } else {
            text << "not registered on a second try (" << s.failure << "); its guess moved "
                 << 100.0 * t.moved_m << " cm with " << map_.scan(index).name << "'s correction";
        }
        log("image", text.str());
    }
}

Outcome Mission::execute(const Proposal& proposal) {
    Outcome outcome;
    if (finished()) {
        outcome.failure = "the mission has ended: " + end_reason_;
        return outcome;
    }
    ++executed_;
    if (proposal.kind == Proposal::Kind::Finish) {
        end_ = MissionEnd::Finished;
        end_reason_ = "Finished: " + proposal.reason;
        outcome.completed = true;
        outcome.pose = pose();
        log("finished", proposal.reason, &proposal);
        planner_.report(proposal, outcome);
        return outcome;
    }
    const double first_yaw = proposal.scan_yaws_rad.empty() ? proposal.goal.yaw_rad : proposal.scan_yaws_rad.front();
    const int refusals_before = refused_motions_;
    refused_contact_.reset();
    if (proposal.waypoints.empty()) {
        outcome.failure = "the proposal has no path";
    } else if (drive(proposal.waypoints, first_yaw, outcome, proposal.kind == Proposal::Kind::CrossDoor)) {
        outcome.completed = true;
        for (std::size_t k = 0; k < proposal.scan_yaws_rad.size(); ++k) {
            if (!images_left()) break;
            if (k > 0 && !turn_to(proposal.scan_yaws_rad[k], outcome)) {
                outcome.completed = false;
                break;
            }
            double unreflected = 0.0;
            // A ring's images hold each other: no look back among them.
            outcome.images.push_back(take_image(unreflected, proposal.scan_yaws_rad.size() == 1));
            outcome.unreflected_share.push_back(unreflected);
            commanded_ = pose();
        }
        // A ring (several images here): registered again as a whole, then its last image closes
        // the loop back to its first.
        const int first = proposal.loop_from_image >= 0 ? proposal.loop_from_image
                          : outcome.images.empty() ? -1 : outcome.images.front();
        if (first >= 0 && outcome.images.size() >= 2) {
            // Each image after the ring's first was registered against its predecessors alone
            // (one 60 deg overlap for the second), or failed to: again against the whole ring,
            // both sides. (The robot's estimate stays anchored to the last image's first
            // registration unless the loop closes.)
            const CorrectionLimit limit{params_.correction_base_m,
                                        params_.correction_base_rad + params_.correction_rad_per_rad * 2.0 * M_PI,
                                        params_.max_tilt_rad};
            for (int i = first + 1; i <= outcome.images.back(); ++i) {
                const bool was = map_.scan(i).registered;
                const Eigen::Isometry3d before = map_.scan(i).T_map_scan;
                const bool ok = map_.retry_registration(i, limit, /*refine=*/true);
                const Eigen::Isometry3d moved = before.inverse() * map_.scan(i).T_map_scan;
                std::ostringstream text;
                text << map_.scan(i).name << ": "
                     << (ok ? (was ? "registered again against the whole ring, moved " : "registered on a second try, against the whole ring, moved ")
                            : "not registered against the whole ring (" + map_.scan(i).failure + ")");
                if (ok) text << 100.0 * moved.translation().norm() << " cm";
                log("image", text.str());
            }
            grid_.update(map_);
        }
        if (outcome.completed && first >= 0 && outcome.images.size() >= 2 && outcome.images.back() - first >= 2) {
            const LoopClosure loop = close_loop(map_, first, outcome.images.back(), params_.loop_closing);
            std::ostringstream text;
            if (loop.closed) {
                text << "ring " << first << ".." << outcome.images.back() << " closed: error "
                     << 100.0 * loop.error_before.translation().norm() << " cm before, "
                     << 100.0 * loop.error_after.translation().norm() << " cm after";
                anchor_to(map_.scan(outcome.images.back()).T_map_scan);
                grid_.update(map_);
            } else {
                text << "ring " << first << ".." << outcome.images.back() << " not closed: " << loop.failure;
            }
            log("loop", text.str(), &proposal);
        }
    }
    // A refused motion means the map and the world disagree where the robot is, most likely its
    // estimated pose: one image from where it stopped registers it again before the next plan.
    const bool image_here = map_.size() > 0 &&
        (robot_pose_from_scan(map_.scan(static_cast<int>(map_.size()) - 1).T_map_scan, robot_).translation() -
         pose().translation()).norm() < 0.3;
    if (!outcome.completed && refused_motions_ > refusals_before && images_left() &&
        params_.relocalise_after_refusal && !image_here) {
        double unreflected = 0.0;
        commanded_ = pose();
        const int index = take_image(unreflected);
        log("relocalise", "after the refused motion: " + map_.scan(index).name + " from where the robot stopped", &proposal);
        outcome.images.push_back(index);
        outcome.unreflected_share.push_back(unreflected);
    }
    // The bump goes where the robot's estimate puts it after that image: the refusal was often
    // the estimate's fault, and a bump drawn from the wrong pose would close a door's middle.
    if (params_.mark_refusals && refused_contact_) mark_refusal(*refused_contact_);
    if (params_.back_off_m > 0 && refused_contact_) back_off(*refused_contact_);
    outcome.pose = pose();
    log("outcome", outcome.completed ? "done, " + std::to_string(outcome.images.size()) + " images"
                                     : "failed: " + outcome.failure, &proposal);
    planner_.report(proposal, outcome);
    return outcome;
}

std::optional<Proposal> Mission::override_view(const Pose2& goal, std::string& why) const {
    const AttributedGrid& grid = grid_.grid();
    const auto start = grid.cell_of(pose().translation());
    const auto cell = grid.cell_of(goal.translation());
    if (!start || !cell) {
        why = "the goal is outside the grid";
        return std::nullopt;
    }
    const GridCell& c = grid.at(cell->x(), cell->y());
    if (!c.is_explored()) {
        why = "the goal lies in unexplored space";
        return std::nullopt;
    }
    if (c.is_wall || !c.is_ground) {
        why = c.is_wall ? "the goal lies on a wall" : "the goal lies on an obstacle, not on ground";
        return std::nullopt;
    }
    if (c.is_blocked) {
        why = "the goal is too near an obstacle for the robot's footprint";
        return std::nullopt;
    }
    const PathPlanner planner(grid);
    const GridPath path = planner.plan(*start, *cell);
    if (!path.found) {
        why = path.failure;
        return std::nullopt;
    }
    Proposal p;
    p.kind = Proposal::Kind::Scan;
    p.mode = planner_.mode();
    p.goal = goal;
    p.scan_yaws_rad = {goal.yaw_rad};
    p.waypoints = planner.waypoints(path);
    p.waypoints.front() = pose().translation();
    p.waypoints.back() = goal.translation();
    p.path_length_m = path.length_m;
    p.reason = "operator's view";
    return p;
}

bool Mission::refuse_door(int door, std::string& why) {
    if (!planner_.refuse_door(door)) {
        why = "there is no door " + std::to_string(door) + " (" + std::to_string(planner_.doors().doors().size()) +
              " known)";
        return false;
    }
    log("operator", "door " + std::to_string(door) + " refused: it will not be crossed");
    return true;
}

void Mission::run(const std::function<void(const Proposal&, const Outcome&)>& on_step) {
    while (!finished()) {
        if (stop_at_limit()) break;
        const Proposal p = propose();
        const Outcome o = execute(p);
        if (on_step) on_step(p, o);
    }
}

}  // namespace nbv
