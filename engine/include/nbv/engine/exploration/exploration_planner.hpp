#pragma once
// The interface of an exploration strategy: from the attributed grid and the robot's estimated
// pose to the next proposal, told afterwards what came of it. Two implement it: the paper's
// next-best-view strategy (nbv_planner.hpp) and the nearest-frontier baseline
// (frontier_planner.hpp). Planners see only the grid and estimated poses, never the truth.
#include <string>
#include <vector>

#include "nbv/engine/exploration/proposal.hpp"
#include "nbv/engine/planning/attributed_grid.hpp"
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

class ExplorationPlanner {
public:
    virtual ~ExplorationPlanner() = default;
    virtual std::string name() const = 0;
    /// The next proposal. The grid's indirect attributes are up to date.
    virtual Proposal propose(const AttributedGrid& grid, const Pose2& robot) = 0;
    /// What came of `proposal` (the one executed, after an operator's override maybe).
    virtual void report(const Proposal& proposal, const Outcome& outcome) = 0;

    ExplorationMode mode() const { return mode_; }
    const std::vector<Space>& spaces() const { return spaces_; }
    const DoorSet& doors() const { return doors_; }
    const std::vector<Blacklisted>& blacklist() const { return blacklist_; }
    /// An operator's refusal of door `index`: it is not proposed again (and does not keep the
    /// exploration from Finished). False when there is no such door.
    bool refuse_door(int index);

protected:
    ExplorationPlanner(ExplorationMode first_mode, int max_failures, double blacklist_radius_m)
        : mode_(first_mode), max_failures_(max_failures), blacklist_radius_m_(blacklist_radius_m) {}
    /// Counts a failed try at the goal near `xy`; after max_failures tries it is blacklisted
    /// with `what` and the failure as its reason.
    void note_failure(const Eigen::Vector2d& xy, const std::string& what, const std::string& failure);
    bool blacklisted(const Eigen::Vector2d& xy) const;

    ExplorationMode mode_;
    std::vector<Space> spaces_;
    DoorSet doors_;
    std::vector<Blacklisted> blacklist_;

private:
    int max_failures_;
    double blacklist_radius_m_;
    std::vector<std::pair<Eigen::Vector2d, int>> failures_;  ///< goal, failed tries
};

}  // namespace nbv
