#pragma once
// The interface of an exploration strategy: from the attributed grid and the robot's estimated
// pose to the next proposal, told afterwards what came of it. Two implement it: the paper's
// next-best-view strategy (nbv_planner.hpp) and the nearest-frontier baseline
// (frontier_planner.hpp). Planners see only the grid and estimated poses, never the truth.
#include <string>
#include <vector>

#include "nbv/engine/exploration/planner_checkpoint.hpp"
#include "nbv/engine/exploration/proposal.hpp"
#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/planning/doors.hpp"

namespace nbv {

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

    /// What the planner remembers now; restore() gives it back to a fresh planner of the same
    /// kind (a resumed mission). Each kind adds its own part to the common one.
    virtual PlannerCheckpoint checkpoint() const;
    virtual void restore(const PlannerCheckpoint& checkpoint);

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
