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

}  // namespace nbv
