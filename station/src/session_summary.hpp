#pragma once
// What a session's summary.json and grid.yaml say, read into types (no OpenCV, no GL): the
// doors, the driven paths and the log the views draw and review prints. Missing keys take their
// defaults (older and partial sessions); a key of the wrong type is an error naming the file.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace nbv::station {

struct SessionDoor {
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    double crossing_yaw_rad = 0.0;
    double width_m = 0.0;
    bool used = false;
    bool refused = false;  ///< the operator refused to cross it
};

/// A path the robot was sent along (a proposal's waypoints) and whether it got there.
struct DrivenPath {
    std::vector<Eigen::Vector2d> waypoints;
    bool completed = false;
};

struct SummaryRoom {
    std::string kind;
    std::size_t images = 0;
    std::string done_reason;
};

struct SummaryLogLine {
    double t_s = 0.0;
    std::string mode, event, text;
};

struct SessionSummary {
    bool finished = false;
    std::string end;         ///< "finished", "stopped", ... ("" in older sessions)
    std::string end_reason;
    double path_length_m = 0.0;
    double mission_time_s = 0.0;
    int refused_motions = 0;
    std::vector<SummaryRoom> rooms;
    std::vector<SessionDoor> doors;
    std::vector<DrivenPath> paths;  ///< the proposals' waypoints (two or more), with their outcome
    std::vector<SummaryLogLine> log;
};

/// summary.json's text; throws drivers::FileError naming `file` and what is wrong.
SessionSummary parse_session_summary(const std::string& text, const std::string& file);

/// grid.yaml's resolution and origin (map_server's keys).
struct GridYaml {
    double resolution_m = 0.0;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
};
/// Throws drivers::FileError naming `file` where there is no usable resolution (> 0, finite) and
/// origin.
GridYaml parse_grid_yaml(const std::string& text, const std::string& file);

}  // namespace nbv::station
