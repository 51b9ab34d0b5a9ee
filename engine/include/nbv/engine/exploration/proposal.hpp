#pragma once
// What an exploration planner proposes next and what came of it: the data that passes between a
// planner, the mission that executes its proposals, and the operator who may approve or override
// them. Plain data, map frame, metres and radians.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "nbv/engine/math/pose2.hpp"

namespace nbv {

enum class ExplorationMode { MakeFirstScan, FastRoomScan, ExploreRoom, ExploreFloor, FindNewRoom, Finished };
const char* to_string(ExplorationMode mode);

/// A rated view: where, and the rating's parts (section III.B).
struct ViewRating {
    double rating = 0.0;        ///< G over the window of the chosen orientation
    double gain = 0.0;          ///< the unknown hits' part of G: what the view would add
    int wall_hits = 0;          ///< t_h inside the window
    int unknown_hits = 0;       ///< t_u inside the window
    int window_beams = 0;       ///< beams inside the window
    /// lambda_min of the window's wall normal information (view_rating.hpp): the weighted beams
    /// on known walls that hold the registration's weakest horizontal direction.
    double registrability = 0.0;
    /// rating x min(1, registrability / the rating's registrable_beams), discounted by the path:
    /// what the choice maximised.
    double quality = 0.0;
};

struct Proposal {
    enum class Kind {
        Scan,       ///< drive to `goal` (maybe where the robot is) and take images at scan_yaws
        CrossDoor,  ///< drive through door `door` to `goal`; no image
        Finish,     ///< nothing left worth doing
    };
    Kind kind = Kind::Finish;
    ExplorationMode mode = ExplorationMode::Finished;
    Pose2 goal{};                          ///< where the robot ends (yaw: of the first image)
    std::vector<double> scan_yaws_rad;     ///< images to take at the goal, in this order
    std::vector<Eigen::Vector2d> waypoints;///< the path, start (the robot) to goal
    double path_length_m = 0.0;
    int door = -1;                         ///< index in the planner's door set (CrossDoor)
    /// For a ring (FastRoomScan): the map image the ring's loop starts from when it is not this
    /// proposal's first image (-1). The mission closes the loop after the last image.
    int loop_from_image = -1;
    ViewRating view;                       ///< for a rated view
    std::string reason;                    ///< why this, in words
};

/// What executing a proposal did.
struct Outcome {
    bool completed = false;
    std::string failure;                   ///< why not (an unreachable goal, a refused motion)
    std::vector<int> images;               ///< indices of the images taken, in the map
    std::vector<double> unreflected_share; ///< per image: beams without an echo / all beams
    Pose2 pose{};                          ///< the robot's estimated pose afterwards
    bool overridden = false;               ///< the operator changed the goal
};

}  // namespace nbv
