// NbvPlanner's FindNewRoom: doors from the grid, the nearest unused one that the footprint
// can cross (approach, door and exit on one path), and the cells kept clear around doors.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fixed_text.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"

namespace nbv {

std::vector<std::uint8_t> NbvPlanner::door_keepout(const AttributedGrid& grid, bool refused_only) const {
    std::vector<Door> kept;
    for (const Door& d : doors_.doors()) {
        if (!refused_only || d.refused) kept.push_back(d);
    }
    return door_discs(grid, kept, params_.door_keepout_m);
}

std::vector<std::uint8_t> NbvPlanner::door_openings(const AttributedGrid& grid) const {
    std::vector<Door> unused;
    for (const Door& d : doors_.doors()) {
        if (!d.used) unused.push_back(d);
    }
    return nbv::door_openings(grid, unused);
}

std::optional<Proposal> NbvPlanner::door_crossing(const AttributedGrid& grid, const Pose2& robot,
                                                  std::string& why) {
    doors_.merge(find_doors(grid, params_.doors));
    door_failures_.resize(doors_.doors().size(), 0);
    const auto start = grid.cell_of(robot.translation());
    if (!start) {
        why = "the robot is outside the grid";
        return std::nullopt;
    }
    const PathPlanner planner(grid, params_.path, door_keepout(grid, /*refused_only=*/true));
    const std::vector<float> costs = planner.costs_from(*start);
    const auto cost_at = [&](const Eigen::Vector2d& xy) {
        const auto c = grid.cell_of(xy);
        return c && planner.passable(c->x(), c->y()) ? costs[static_cast<std::size_t>(c->y()) * grid.cols() + c->x()]
                                                     : std::numeric_limits<float>::infinity();
    };
    std::optional<Proposal> best;
    int unused = 0;
    std::vector<std::string> problems;  // of each unused door that cannot be crossed
    const auto problem = [&](std::size_t d, const std::string& text) {
        problems.push_back("door " + std::to_string(d) + ": " + text);
    };
    for (std::size_t d = 0; d < doors_.doors().size(); ++d) {
        const Door& door = doors_.doors()[d];
        if (door.used || door.refused) continue;
        ++unused;
        if (door_failures_[d] >= params_.max_failures) {
            problem(d, "given up after " + std::to_string(door_failures_[d]) + " failed crossings");
            continue;
        }
        // Centre the crossing line on the door's free band: across the door, at a few depths
        // through it, the middle of the run of free cells around the point of most clearance
        // (sub-cell: the run's ends are the jambs' cells on either side).
        const Eigen::Vector2d axis(std::cos(door.crossing_yaw_rad), std::sin(door.crossing_yaw_rad));
        const Eigen::Vector2d across(-axis.y(), axis.x());
        const double cell_m = grid.config().cell_m;
        const auto free_at = [&](const Eigen::Vector2d& p) {
            const auto c = grid.cell_of(p);
            return c && grid.explored(c->x(), c->y()) && !grid.has_low_obstacle(c->x(), c->y());
        };
        double offset_sum = 0.0;
        int offsets = 0;
        float most = -1.0f;
        for (double depth = -2 * cell_m; depth <= 2 * cell_m + 1e-9; depth += cell_m) {
            const Eigen::Vector2d base = door.center + depth * axis;
            double best_s = 0.0;
            float best_clearance = -1.0f;
            for (double s = -0.5 * door.width_m; s <= 0.5 * door.width_m; s += 0.25 * cell_m) {
                const auto c = grid.cell_of(base + s * across);
                if (!c) continue;
                const float clearance = planner.clearance_m(c->x(), c->y());
                if (clearance > best_clearance) best_clearance = clearance, best_s = s;
            }
            if (best_clearance <= 0.0f || !free_at(base + best_s * across)) continue;
            double lo = best_s, hi = best_s;
            const double step = 0.25 * cell_m;
            while (hi - lo < params_.doors.max_width_m && free_at(base + (lo - step) * across)) lo -= step;
            while (hi - lo < params_.doors.max_width_m && free_at(base + (hi + step) * across)) hi += step;
            if (hi - lo >= params_.doors.max_width_m) continue;  // not between the jambs here
            offset_sum += 0.5 * (lo + hi), ++offsets;
            most = std::max(most, best_clearance);
        }
        const Eigen::Vector2d centre = door.center + (offsets ? offset_sum / offsets : 0.0) * across;
        // Where the robot comes from decides the way through: on each side the first place at
        // about the approach distance from where the straight line to the door stays passable.
        Eigen::Vector2d approach = centre, dir = axis;
        float approach_cost = std::numeric_limits<float>::infinity();
        for (const double sign : {-1.0, 1.0}) {
            for (const double f : {1.0, 0.85, 1.15, 0.7, 1.35}) {
                const Eigen::Vector2d at = centre + sign * f * params_.door_approach_m * axis;
                const float cost = cost_at(at);
                if (!std::isfinite(cost) || !planner.segment_passable(at, centre)) continue;
                if (cost < approach_cost) approach_cost = cost, approach = at, dir = -sign * axis;
                break;
            }
        }
        if (!std::isfinite(approach_cost)) {
            // Where the footprint is wider than the door, that is why.
            const double footprint_m = 2.0 * grid.config().robot_radius_m;
            problem(d, door.width_m < footprint_m
                           ? "too narrow: " + fixed(door.width_m) + " m between the jambs, the footprint is " +
                                 fixed(footprint_m) + " m across"
                           : "no side can be reached");
            continue;
        }
        // The far side: as far as the straight line stays passable, at least the robot's radius
        // plus a margin past the door.
        double exit = 0.0;
        const double step = 0.5 * grid.config().cell_m;
        for (double s = 0.0; s <= params_.door_exit_m + 1e-9; s += step) {
            const auto c = grid.cell_of(centre + s * dir);
            if (!c || !planner.passable(c->x(), c->y())) break;
            exit = s;
        }
        const double min_exit = grid.config().robot_radius_m + 0.2;
        if (exit < min_exit) {
            problem(d, "the far side is not known free for " + fixed(min_exit) + " m");
            continue;
        }
        const Eigen::Vector2d beyond = centre + exit * dir;
        const auto approach_cell = grid.cell_of(approach);
        const GridPath path = planner.plan(*start, *approach_cell);
        if (!path.found) {
            problem(d, path.failure);
            continue;
        }
        const double total = path.length_m + (beyond - approach).norm();
        if (best && best->path_length_m <= total) continue;
        Proposal p;
        p.kind = Proposal::Kind::CrossDoor;
        p.mode = ExplorationMode::FindNewRoom;
        p.door = static_cast<int>(d);
        p.waypoints = planner.waypoints(path);
        p.waypoints.front() = robot.translation();
        p.waypoints.back() = approach;
        p.waypoints.push_back(beyond);
        const double yaw = std::atan2(dir.y(), dir.x());
        p.goal = {beyond.x(), beyond.y(), yaw};
        p.path_length_m = total;
        std::ostringstream out;
        out << "door " << d << " at (" << fixed(centre.x()) << ", " << fixed(centre.y()) << "), "
            << fixed(door.width_m) << " m wide, unused: approach " << fixed(path.length_m)
            << " m, cross " << fixed((beyond - approach).norm()) << " m (clearance "
            << fixed(most) << " m at the door)";
        p.reason = out.str();
        best = p;
    }
    if (!best) {
        const auto refused = std::count_if(doors_.doors().begin(), doors_.doors().end(), [](const Door& d) { return d.refused; });
        std::string listed;
        for (const std::string& text : problems) listed += (listed.empty() ? "" : "; ") + text;
        why = unused == 0 ? "no unused door" : "no unused door can be crossed (" + listed + ")";
        if (refused > 0) why += " (" + std::to_string(refused) + " refused by the operator)";
    }
    return best;
}

}  // namespace nbv
