#pragma once
// What a mission is at one moment, as plain data, for a mission resumed after its process died
// (Mission's checkpoint constructor): the map's images (their points are the session's files),
// its graph, the grid's drives and bumps, the robot's estimate with its uncertainty, the log and
// the counts, and the planner's memory. Taken after every image and every executed proposal.
#include <Eigen/Core>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "nbv/engine/exploration/mission_log.hpp"
#include "nbv/engine/exploration/odometry_uncertainty.hpp"
#include "nbv/engine/exploration/planner_checkpoint.hpp"
#include "nbv/engine/math/pose2.hpp"
#include "nbv/engine/registration/pose_graph.hpp"
#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {

struct MissionCheckpoint {
    std::vector<MappedScanRecord> images;
    std::vector<PoseConstraint> constraints;  ///< ring loop closures
    std::vector<PoseConstraint> graph_edges;  ///< odometry and pairwise registrations
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> driven;
    std::vector<Eigen::Vector2d> bumps;
    Pose2 estimate{};   ///< the robot's estimated pose
    Pose2 commanded{};  ///< where the open-loop commands had put it
    /// The odometry's motion since the last image (Mission::odometry_since_image()'s edge).
    Pose2 odometry_since_image{};
    OdometryTrackState since_anchor;  ///< the estimate's odometry since its anchor
    OdometryTrackState since_image;   ///< the odometry since the last image
    std::vector<LogEntry> log;
    double path_length_m = 0.0;
    std::vector<double> image_path_m;
    int refused_motions = 0;
    int executed = 0;
    double mission_time_s = 0.0;  ///< the base's clock: a resumed base goes on from here
    std::vector<std::tuple<int, int, int>> logged_rejections;
    PlannerCheckpoint planner;
};

}  // namespace nbv
