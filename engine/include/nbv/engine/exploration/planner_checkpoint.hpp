#pragma once
// What an exploration planner remembers between proposals, as plain data: a resumed mission
// (Mission's checkpoint constructor) gives it back to a fresh planner of the same kind, which
// then goes on as the one before would have.
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "nbv/engine/exploration/proposal.hpp"
#include "nbv/engine/planning/doors.hpp"

namespace nbv {

enum class SpaceKind { Room, Floor };
const char* to_string(SpaceKind kind);

/// A room or floor (corridor) the robot entered and scanned around (FastRoomScan).
struct Space {
    SpaceKind kind = SpaceKind::Room;
    Eigen::Vector2d ring_center = Eigen::Vector2d::Zero();
    double unreflected_share = 0.0;  ///< mean over the ring's images
    std::vector<int> images;         ///< every image taken while exploring it
    bool done = false;
    std::string done_reason;
};

/// A goal given up after failed tries, with why.
struct Blacklisted {
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    double radius_m = 0.0;
    std::string reason;
};

struct PlannerCheckpoint {
    // Every planner's.
    ExplorationMode mode = ExplorationMode::MakeFirstScan;
    std::vector<Space> spaces;
    std::vector<Door> doors;
    std::vector<Blacklisted> blacklist;
    std::vector<std::pair<Eigen::Vector2d, int>> failures;  ///< goal, failed tries
    // The next-best-view planner's (NbvPlanner).
    std::vector<int> door_failures;
    std::vector<Eigen::Vector2d> view_positions;
    int first_ring_images = 0;
    int current_space = -1;
    std::vector<int> ring_images;
    std::vector<double> ring_unreflected;
    // The nearest-frontier baseline's (FrontierPlanner).
    std::vector<Eigen::Vector2d> goals;
    std::vector<Eigen::Vector2d> given_up;
    bool give_up_pending = false;
};

}  // namespace nbv
