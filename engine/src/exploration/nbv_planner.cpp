#include "nbv/engine/exploration/nbv_planner.hpp"

#include "fixed_text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace nbv {

RatingParams NbvParams::make_rating(double weight_wall, double weight_unknown) {
    RatingParams p;
    p.weight_wall = weight_wall;
    p.weight_unknown = weight_unknown;
    p.window_rad = M_PI;  // RoSi's 180 deg cone looks at one half-space
    // A corridor's side walls alone do not hold an image along it: a window needs known walls
    // facing each horizontal direction, in all worth this many beams at full weight (a door's
    // jamb at 3 m is about 15 beams, a 2 m end wall at 7 m about 10).
    p.registrable_beams = 8.0;
    return p;
}

NbvPlanner::NbvPlanner(NbvParams params)
    : ExplorationPlanner(ExplorationMode::MakeFirstScan, params.max_failures, params.blacklist_radius_m),
      params_(std::move(params)) {
    if (params_.ring_images < 2 || params_.min_gain_share <= 0 || params_.min_overlap_share < 0 ||
        params_.path_decay_m <= 0 || params_.max_views_per_space < 1 || params_.max_failures < 1 ||
        params_.door_approach_m <= 0 || params_.door_exit_m <= 0) {
        throw std::invalid_argument(
            "NbvParams: need ring_images >= 2, min_gain_share > 0, min_overlap_share >= 0, "
            "path_decay_m > 0, max_views_per_space >= 1, max_failures >= 1 and positive door distances");
    }
}

Proposal NbvPlanner::ring_here(const Pose2& robot, int first, int images, std::string reason) const {
    Proposal p;
    p.kind = Proposal::Kind::Scan;
    p.mode = mode_;
    p.goal = robot;
    const int n = params_.ring_images;
    for (int k = first; k < first + images; ++k) p.scan_yaws_rad.push_back(wrap_angle(robot.yaw_rad + 2.0 * M_PI * k / n));
    p.goal.yaw_rad = p.scan_yaws_rad.front();
    p.waypoints = {robot.translation()};
    // The ring's loop runs from its first image, which MakeFirstScan may have taken already.
    if (first > 0 && !ring_images_.empty()) p.loop_from_image = ring_images_.front();
    p.reason = std::move(reason);
    return p;
}

std::optional<Proposal> NbvPlanner::best_view(const AttributedGrid& grid, const PathPlanner& planner,
                                              const Pose2& robot, const RatingParams& rating,
                                              std::string& why, const std::vector<std::uint8_t>& opaque) const {
    const auto start = grid.cell_of(robot.translation());
    if (!start) {
        why = "the robot is outside the grid";
        return std::nullopt;
    }
    const ViewRatings ratings = rate_views(grid, rating, opaque);
    // A second image facing the other way sees beams the first does not (RoSi's half-space).
    const bool opposite_apart = 2 * ratings.window_beams <= rating.beams;
    const std::vector<float> costs = planner.costs_from(*start);
    const double min_gain = params_.min_gain_share * ratings.window_beams * rating.weight_unknown;
    const double min_walls = params_.min_overlap_share * ratings.window_beams;
    const double view_clearance_m = grid.config().robot_radius_m + params_.view_clearance_margin_m;
    const auto second_image = [&](std::size_t i) {
        return opposite_apart && ratings.opposite_gain[i] >= min_gain && ratings.opposite_wall_hits[i] >= min_walls;
    };
    // What the stop adds: the unknown its images would see. The known walls they see are the
    // overlap a registration needs (min_overlap_share, the registrable share), not coverage.
    const auto stop_gain = [&](std::size_t i) {
        return ratings.gain[i] + (second_image(i) ? ratings.opposite_gain[i] : 0.0f);
    };
    std::size_t best = ratings.rating.size();
    double best_quality = -1.0, best_gain_seen = 0.0;
    int reachable = 0, low_overlap = 0;
    for (int r = 0; r < grid.rows(); ++r) {
        for (int c = 0; c < grid.cols(); ++c) {
            const std::size_t i = ratings.index(c, r);
            if (ratings.rating[i] < 0 || !std::isfinite(costs[i]) || !planner.passable(c, r)) continue;
            if (planner.clearance_m(c, r) < view_clearance_m) continue;
            const Eigen::Vector2d xy = grid.cell_center(c, r);
            if (blacklisted(xy)) continue;
            const bool near_earlier = std::any_of(view_positions_.begin(), view_positions_.end(), [&](const Eigen::Vector2d& v) {
                return (v - xy).norm() < params_.min_view_separation_m;
            });
            if (near_earlier) continue;
            ++reachable;
            if (ratings.gain[i] < min_gain) {
                best_gain_seen = std::max(best_gain_seen, static_cast<double>(ratings.gain[i]));
                continue;
            }
            if (ratings.window_wall_hits[i] < min_walls) {
                ++low_overlap;
                continue;
            }
            const double quality = stop_gain(i) * ratings.registrable_share(i, rating) *
                                   std::exp(-costs[i] / params_.path_decay_m);
            if (quality > best_quality) best_quality = quality, best = i;
        }
    }
    if (best == ratings.rating.size()) {
        std::ostringstream out;
        out << "no view worth taking: best gain " << fixed(best_gain_seen, 1) << " < "
            << fixed(min_gain, 1) << " (" << reachable << " reachable candidates";
        if (low_overlap) {
            out << "; " << low_overlap << " more would gain enough but see too few known walls ("
                << fixed(min_walls, 0) << " beams) to be registered";
        }
        out << ")";
        why = out.str();
        return std::nullopt;
    }
    const int col = static_cast<int>(best % grid.cols()), row = static_cast<int>(best / grid.cols());
    const GridPath path = planner.plan(*start, {col, row});
    if (!path.found) {
        why = "the best view cannot be reached: " + path.failure;
        return std::nullopt;
    }
    Proposal p;
    p.kind = Proposal::Kind::Scan;
    p.mode = mode_;
    const Eigen::Vector2d xy = grid.cell_center(col, row);
    p.goal = {xy.x(), xy.y(), wrap_angle(ratings.yaw_rad[best])};
    p.scan_yaws_rad = {p.goal.yaw_rad};
    if (second_image(best)) p.scan_yaws_rad.push_back(wrap_angle(p.goal.yaw_rad + M_PI));
    p.waypoints = planner.waypoints(path);
    p.waypoints.front() = robot.translation();
    p.path_length_m = path.length_m;
    p.view = {ratings.rating[best], ratings.gain[best], ratings.window_wall_hits[best],
              ratings.window_unknown_hits[best], ratings.window_beams, ratings.registrability[best],
              best_quality};
    std::ostringstream out;
    out << "best view: G " << fixed(p.view.rating, 1) << " (t_h " << p.view.wall_hits << ", t_u "
        << p.view.unknown_hits << " of " << p.view.window_beams << " beams, gain "
        << fixed(p.view.gain, 1) << ", registrability " << fixed(p.view.registrability, 1)
        << ")";
    if (p.scan_yaws_rad.size() > 1) {
        out << " and facing back (gain " << fixed(ratings.opposite_gain[best], 1) << ", t_h "
            << ratings.opposite_wall_hits[best] << ")";
    }
    out << ", path " << fixed(path.length_m) << " m, quality "
        << fixed(best_quality, 1);
    p.reason = out.str();
    return p;
}

Proposal NbvPlanner::propose(const AttributedGrid& grid, const Pose2& robot) {
    if (mode_ == ExplorationMode::MakeFirstScan) {
        return ring_here(robot, 0, 1, "the first image, from the start");
    }
    if (mode_ == ExplorationMode::FastRoomScan) {
        const int images = params_.ring_images - first_ring_images_;
        std::ostringstream out;
        out << images << " images " << fixed(360.0 / params_.ring_images, 0)
            << " deg apart here, then the loop is closed and room or floor decided";
        if (first_ring_images_ > 0) return ring_here(robot, first_ring_images_, images, out.str());
        // After a door the ring starts looking back through it: its first image overlaps the
        // known side, the others then overlap it.
        Pose2 back = robot;
        back.yaw_rad = wrap_angle(robot.yaw_rad + M_PI);
        out << " (the first looking back through the door)";
        return ring_here(back, 0, images, out.str());
    }
    if (mode_ == ExplorationMode::ExploreRoom || mode_ == ExplorationMode::ExploreFloor) {
        Space& space = spaces_.at(current_space_);
        std::string why;
        if (static_cast<int>(space.images.size()) - params_.ring_images < params_.max_views_per_space) {
            const RatingParams& rating = space.kind == SpaceKind::Room ? params_.room_rating : params_.floor_rating;
            doors_.merge(find_doors(grid, params_.doors));
            const PathPlanner within(grid, params_.path, door_keepout(grid));
            if (auto view = best_view(grid, within, robot, rating, why, door_openings(grid))) return *view;
        } else {
            why = "the most views a space may take (" + std::to_string(params_.max_views_per_space) + ")";
        }
        space.done = true;
        space.done_reason = why;
        mode_ = ExplorationMode::FindNewRoom;
    }
    if (mode_ == ExplorationMode::FindNewRoom) {
        std::string door_why;
        if (auto crossing = door_crossing(grid, robot, door_why)) return *crossing;
        // No door left: a last look over everything reachable, any space, before finishing.
        std::string view_why;
        // Anywhere but through a door the operator refused.
        const PathPlanner anywhere(grid, params_.path, door_keepout(grid, /*refused_only=*/true));
        if (auto view = best_view(grid, anywhere, robot, params_.room_rating, view_why)) {
            view->mode = ExplorationMode::FindNewRoom;
            view->reason = door_why + "; left over anywhere reachable: " + view->reason;
            return *view;
        }
        mode_ = ExplorationMode::Finished;
        Proposal p;
        p.kind = Proposal::Kind::Finish;
        p.mode = mode_;
        p.goal = robot;
        p.reason = door_why + "; " + view_why;
        return p;
    }
    Proposal p;
    p.kind = Proposal::Kind::Finish;
    p.mode = ExplorationMode::Finished;
    p.goal = robot;
    p.reason = "finished";
    return p;
}

void NbvPlanner::report(const Proposal& proposal, const Outcome& outcome) {
    if (!outcome.completed) {
        // Images taken anyway (the mission's re-localisation) belong to the space.
        for (int image : outcome.images) {
            view_positions_.push_back(outcome.pose.translation());
            if (current_space_ >= 0) spaces_[current_space_].images.push_back(image);
        }
        if (proposal.kind == Proposal::Kind::CrossDoor && proposal.door >= 0) {
            door_failures_.resize(doors_.doors().size(), 0);
            ++door_failures_.at(proposal.door);
        }
        note_failure(proposal.goal.translation(),
                     proposal.kind == Proposal::Kind::CrossDoor ? "crossing the door" : "the view",
                     outcome.failure);
        return;
    }
    for (std::size_t k = 0; k < outcome.images.size(); ++k) view_positions_.push_back(outcome.pose.translation());
    if (proposal.kind == Proposal::Kind::CrossDoor) {
        doors_.mark_used(static_cast<std::size_t>(proposal.door));
        mode_ = ExplorationMode::FastRoomScan;
        first_ring_images_ = 0;
        return;
    }
    if (proposal.kind != Proposal::Kind::Scan) return;
    if (mode_ == ExplorationMode::MakeFirstScan) {
        ring_images_.assign(outcome.images.begin(), outcome.images.end());
        ring_unreflected_ = outcome.unreflected_share;
        first_ring_images_ = static_cast<int>(outcome.images.size());
        mode_ = ExplorationMode::FastRoomScan;
        return;
    }
    if (mode_ == ExplorationMode::FastRoomScan) {
        if (first_ring_images_ == 0) ring_images_.clear(), ring_unreflected_.clear();
        ring_images_.insert(ring_images_.end(), outcome.images.begin(), outcome.images.end());
        ring_unreflected_.insert(ring_unreflected_.end(), outcome.unreflected_share.begin(), outcome.unreflected_share.end());
        first_ring_images_ = 0;
        Space space;
        space.ring_center = outcome.pose.translation();
        double sum = 0.0;
        for (double s : ring_unreflected_) sum += s;
        space.unreflected_share = ring_unreflected_.empty() ? 0.0 : sum / ring_unreflected_.size();
        space.kind = space.unreflected_share >= params_.floor_unreflected_share ? SpaceKind::Floor : SpaceKind::Room;
        space.images = ring_images_;
        spaces_.push_back(space);
        current_space_ = static_cast<int>(spaces_.size()) - 1;
        mode_ = space.kind == SpaceKind::Room ? ExplorationMode::ExploreRoom : ExplorationMode::ExploreFloor;
        return;
    }
    if (current_space_ >= 0) {
        Space& space = spaces_[current_space_];
        space.images.insert(space.images.end(), outcome.images.begin(), outcome.images.end());
    }
}

PlannerCheckpoint NbvPlanner::checkpoint() const {
    PlannerCheckpoint c = ExplorationPlanner::checkpoint();
    c.door_failures = door_failures_;
    c.view_positions = view_positions_;
    c.first_ring_images = first_ring_images_;
    c.current_space = current_space_;
    c.ring_images = ring_images_;
    c.ring_unreflected = ring_unreflected_;
    return c;
}

void NbvPlanner::restore(const PlannerCheckpoint& c) {
    ExplorationPlanner::restore(c);
    door_failures_ = c.door_failures;
    view_positions_ = c.view_positions;
    first_ring_images_ = c.first_ring_images;
    current_space_ = c.current_space < static_cast<int>(spaces_.size()) ? c.current_space : -1;
    ring_images_ = c.ring_images;
    ring_unreflected_ = c.ring_unreflected;
}

}  // namespace nbv
