#pragma once
// The mission's log: typed events, each line with its mission time, mode and figures; turned
// into text for people only where the text field says.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "nbv/engine/exploration/proposal.hpp"

namespace nbv {

/// What a line of the mission's log reports.
enum class MissionEvent {
    Proposal,    ///< the next view or door the planner proposes (with its goal and path)
    Outcome,     ///< how the proposal's motion and images went (LogEntry::completed)
    Image,       ///< an image taken and registered, or not
    Operator,    ///< an operator's action
    Loop,        ///< a ring's loop closed
    Relocalise,  ///< an image taken to correct the pose estimate
    LookBack,    ///< an image facing back along an unconstrained direction
    Graph,       ///< the pose graph left out an edge, or did not converge
    Bump,        ///< a refused motion marked on the grid
    BackOff,     ///< the robot backed off after a refused motion
    Finished,    ///< the planner found nothing more to do
    Stopped,     ///< the mission was stopped (a limit or an operator)
    Resumed,     ///< the mission went on from a checkpoint after its process had ended
    Device,      ///< a device request failed: tried again, or the mission ends
};
/// "proposal", "outcome", "image", "operator", "loop", "relocalise", "look back", "graph",
/// "bump", "back off", "finished", "stopped", "resumed", "device".
const char* to_string(MissionEvent event);

/// One line of the mission's log: a proposal, an outcome or an operator's action.
struct LogEntry {
    double mission_time_s = 0.0;
    ExplorationMode mode = ExplorationMode::MakeFirstScan;
    MissionEvent event = MissionEvent::Image;
    std::string text;   ///< for people: what happened, with its figures
    bool completed = false;  ///< of an Outcome: the motion reached its goal
    Pose2 goal{};
    ViewRating view{};
    double path_length_m = 0.0;
    std::vector<Eigen::Vector2d> waypoints;  ///< of a proposal: the path to drive
};

}  // namespace nbv
