#include "nbv/engine/exploration/mission.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "nbv/engine/planning/grid_path.hpp"
#include "fixed_text.hpp"

namespace nbv {

GridConfig grid_config_for(const RobotDescription& robot, GridConfig config) {
    config.robot_radius_m = robot.footprint_radius_m;
    config.platform_height_m = robot.height_m;
    config.low_obstacle_min_m = robot.step_height_m;
    return config;
}

namespace {

/// The grid's robot fields are the robot's.
MissionParams for_robot(MissionParams params, const RobotDescription& robot) {
    params.grid = grid_config_for(robot, params.grid);
    return params;
}

}  // namespace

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
      localizer_(params_.localizer, robot_, params_.grid.floor_z_m, base.odometry()),
      commanded_(base.odometry()) {
    if (params_.max_scans < 0 || params_.max_proposals < 1 || !(params_.max_mission_time_s > 0)) {
        throw std::invalid_argument(
            "MissionParams: need max_scans >= 0 (0: no limit), max_proposals >= 1 and max_mission_time_s > 0");
    }
    if (!(params_.back_off_m >= 0)) {
        throw std::invalid_argument("MissionParams: back_off_m must be >= 0");
    }
    if (!(params_.bump_reach_m >= 0)) {
        throw std::invalid_argument("MissionParams: bump_reach_m must be >= 0");
    }
    if (!(params_.look_back_min_drive_m >= 0)) {
        throw std::invalid_argument("MissionParams: look_back_min_drive_m must be >= 0");
    }
}

Pose2 Mission::pose() const { return localizer_.pose(base_.odometry()); }

LogEntry& Mission::log(MissionEvent event, std::string text, const Proposal* proposal) {
    LogEntry e;
    e.mission_time_s = base_.time_s();
    e.mode = proposal ? proposal->mode : planner_.mode();
    e.event = event;
    e.text = std::move(text);
    if (proposal) e.goal = proposal->goal, e.view = proposal->view, e.path_length_m = proposal->path_length_m;
    if (proposal && e.event == MissionEvent::Proposal) e.waypoints = proposal->waypoints;
    log_.push_back(std::move(e));
    return log_.back();
}

void Mission::log_operator(const std::string& text) { log(MissionEvent::Operator, text); }

const char* to_string(MissionEnd end) {
    switch (end) {
        case MissionEnd::Running: return "running";
        case MissionEnd::Finished: return "finished";
        case MissionEnd::ImageLimit: return "image_limit";
        case MissionEnd::TimeLimit: return "time_limit";
        case MissionEnd::ProposalLimit: return "proposal_limit";
        case MissionEnd::Stopped: return "stopped";
        case MissionEnd::DeviceFault: return "device_fault";
    }
    return "?";
}

void Mission::end_with(MissionEnd end, std::string reason) {
    end_ = end;
    end_reason_ = std::move(reason);
    // A mission that will not go on (Stopped and DeviceFault may be resumed): what the robot
    // knows at the end places the images it could not register on the way.
    if (end == MissionEnd::Finished || is_limit(end)) register_left_images();
}

void Mission::stop(const std::string& reason) {
    if (finished()) return;
    end_with(MissionEnd::Stopped, reason);
    log(MissionEvent::Stopped, reason);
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
    end_with(limit, why.str());
    log(MissionEvent::Stopped, end_reason_);
    return true;
}

Proposal Mission::propose() {
    Proposal p = planner_.propose(grid_.grid(), pose());
    log(MissionEvent::Proposal, p.reason, &p);
    return p;
}

Outcome Mission::execute(const Proposal& proposal) {
    Outcome outcome;
    if (interrupted() && !finished()) end_on_device("the mission", DeviceStatus::Interrupted, "before the proposal began");
    if (finished()) {
        outcome.failure = "the mission has ended: " + end_reason_;
        return outcome;
    }
    ++executed_;
    if (proposal.kind == Proposal::Kind::Finish) {
        end_with(MissionEnd::Finished, "Finished: " + proposal.reason);
        outcome.completed = true;
        outcome.pose = pose();
        log(MissionEvent::Finished, proposal.reason, &proposal);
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
            const int index = take_image(unreflected, proposal.scan_yaws_rad.size() == 1);
            if (index < 0) {
                outcome.completed = false;
                outcome.failure = end_reason_;
                break;
            }
            outcome.images.push_back(index);
            outcome.unreflected_share.push_back(unreflected);
            commanded_ = pose();
            if (finished()) {  // a look back's device failed
                outcome.completed = false;
                outcome.failure = end_reason_;
                break;
            }
        }
        if (finished()) return abandon(proposal, outcome);
        // A ring (several images here): registered again as a whole, then its last image closes
        // the loop back to its first.
        const int first = proposal.loop_from_image >= 0 ? proposal.loop_from_image
                          : outcome.images.empty() ? -1 : outcome.images.front();
        if (first >= 0 && outcome.images.size() >= 2) {
            // Each image after the ring's first was registered against its predecessors alone
            // (one 60 deg overlap for the second), or failed to: again against the whole ring,
            // both sides. (The robot's estimate stays anchored to the last image's first
            // registration unless the loop closes.)
            const CorrectionLimit limit = localizer_.ring_limit();
            for (int i = first + 1; i <= outcome.images.back(); ++i) {
                const bool was = map_.scan(i).registered;
                const Eigen::Isometry3d before = map_.scan(i).T_map_scan;
                const bool ok = map_.retry_registration(i, limit, /*refine=*/true);
                const Eigen::Isometry3d moved = before.inverse() * map_.scan(i).T_map_scan;
                std::ostringstream text;
                text << map_.scan(i).name << ": "
                     << (ok ? (was ? "registered again against the whole ring, moved " : "registered on a second try, against the whole ring, moved ")
                            : "not registered against the whole ring (" + map_.scan(i).failure + ")");
                if (ok) text << fixed(100.0 * moved.translation().norm(), 1) << " cm";
                log(MissionEvent::Image, text.str());
            }
            grid_.update(map_);
        }
        if (outcome.completed && first >= 0 && outcome.images.size() >= 2 && outcome.images.back() - first >= 2) {
            const LoopClosure loop = close_loop(map_, first, outcome.images.back(), params_.loop_closing);
            std::ostringstream text;
            if (loop.closed) {
                text << "ring " << first << ".." << outcome.images.back() << " closed: error "
                     << fixed(100.0 * loop.error_before.translation().norm(), 1) << " cm before, "
                     << fixed(100.0 * loop.error_after.translation().norm(), 1) << " cm after";
                if (params_.map.graph.enabled) {
                    map_.optimise();
                    log_graph();
                }
                localizer_.anchor(map_.scan(outcome.images.back()).T_map_scan, base_.odometry());
                grid_.update(map_);
            } else {
                text << "ring " << first << ".." << outcome.images.back() << " not closed: " << loop.failure;
            }
            log(MissionEvent::Loop, text.str(), &proposal);
        }
    }
    // A refused motion means the map and the world disagree where the robot is, most likely its
    // estimated pose: one image from where it stopped registers it again before the next plan.
    const bool image_here = map_.size() > 0 &&
        (robot_pose_from_scan(map_.scan(static_cast<int>(map_.size()) - 1).T_map_scan, robot_).translation() -
         pose().translation()).norm() < 0.3;
    if (finished()) return abandon(proposal, outcome);  // a device failed, or the interrupt
    if (!outcome.completed && refused_motions_ > refusals_before && images_left() &&
        params_.relocalise_after_refusal && !image_here) {
        double unreflected = 0.0;
        commanded_ = pose();
        const int index = take_image(unreflected);
        if (index < 0) return abandon(proposal, outcome);
        log(MissionEvent::Relocalise, "after the refused motion: " + map_.scan(index).name + " from where the robot stopped", &proposal);
        outcome.images.push_back(index);
        outcome.unreflected_share.push_back(unreflected);
    }
    // The bump goes where the robot's estimate puts it after that image: the refusal was often
    // the estimate's fault, and a bump drawn from the wrong pose would close a door's middle.
    if (params_.mark_refusals && refused_contact_) mark_refusal(*refused_contact_);
    if (params_.back_off_m > 0 && refused_contact_) back_off(*refused_contact_);
    if (finished()) return abandon(proposal, outcome);
    outcome.pose = pose();
    log(MissionEvent::Outcome, outcome.completed ? "done, " + std::to_string(outcome.images.size()) + " images"
                                                 : "failed: " + outcome.failure, &proposal)
        .completed = outcome.completed;
    planner_.report(proposal, outcome);
    return outcome;
}

Outcome Mission::abandon(const Proposal& proposal, Outcome& outcome) {
    outcome.completed = false;
    if (outcome.failure.empty()) outcome.failure = end_reason_;
    outcome.pose = pose();
    log(MissionEvent::Outcome, "abandoned: " + end_reason_, &proposal).completed = false;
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
    log(MissionEvent::Operator, "door " + std::to_string(door) + " refused: it will not be crossed");
    return true;
}

void Mission::run(const std::function<void(const Proposal&, const Outcome&)>& on_step) {
    while (!finished()) {
        if (interrupted()) {
            end_on_device("the mission", DeviceStatus::Interrupted, "between proposals");
            break;
        }
        if (stop_at_limit()) break;
        const Proposal p = propose();
        const Outcome o = execute(p);
        if (on_step) on_step(p, o);
    }
}

}  // namespace nbv
