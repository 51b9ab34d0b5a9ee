#include "nbv/engine/exploration/exploration_planner.hpp"
#include "nbv/engine/exploration/proposal.hpp"

namespace nbv {

const char* to_string(ExplorationMode mode) {
    switch (mode) {
        case ExplorationMode::MakeFirstScan: return "MakeFirstScan";
        case ExplorationMode::FastRoomScan: return "FastRoomScan";
        case ExplorationMode::ExploreRoom: return "ExploreRoom";
        case ExplorationMode::ExploreFloor: return "ExploreFloor";
        case ExplorationMode::FindNewRoom: return "FindNewRoom";
        case ExplorationMode::Finished: return "Finished";
    }
    return "?";
}

const char* to_string(SpaceKind kind) { return kind == SpaceKind::Room ? "room" : "floor"; }

bool ExplorationPlanner::blacklisted(const Eigen::Vector2d& xy) const {
    for (const Blacklisted& b : blacklist_) {
        if ((b.position - xy).norm() <= b.radius_m) return true;
    }
    return false;
}

bool ExplorationPlanner::refuse_door(int index) {
    if (index < 0 || index >= static_cast<int>(doors_.doors().size())) return false;
    doors_.mark_refused(static_cast<std::size_t>(index));
    return true;
}

PlannerCheckpoint ExplorationPlanner::checkpoint() const {
    PlannerCheckpoint c;
    c.mode = mode_;
    c.spaces = spaces_;
    c.doors = doors_.doors();
    c.blacklist = blacklist_;
    c.failures = failures_;
    return c;
}

void ExplorationPlanner::restore(const PlannerCheckpoint& c) {
    mode_ = c.mode;
    spaces_ = c.spaces;
    doors_ = DoorSet(c.doors);
    blacklist_ = c.blacklist;
    failures_ = c.failures;
}

void ExplorationPlanner::note_failure(const Eigen::Vector2d& xy, const std::string& what, const std::string& failure) {
    for (auto& [where, tries] : failures_) {
        if ((where - xy).norm() < blacklist_radius_m_) {
            if (++tries == max_failures_) {
                blacklist_.push_back({xy, blacklist_radius_m_, what + " failed " + std::to_string(tries) + " times: " + failure});
            }
            return;
        }
    }
    failures_.emplace_back(xy, 1);
    if (max_failures_ <= 1) blacklist_.push_back({xy, blacklist_radius_m_, what + " failed: " + failure});
}

}  // namespace nbv
