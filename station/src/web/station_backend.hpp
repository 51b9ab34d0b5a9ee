#pragma once
// What the web station serves and commands, whatever stands behind it: a live supervised
// exploration (operator_loop.hpp) or a finished session under review (review_backend.hpp).
// Plain data and one interface; no HTTP here (web_server.hpp is the only HTTP code).
#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/engine/exploration/proposal.hpp"
#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/planning/view_rating.hpp"
#include "nbv/engine/robot_description.hpp"
#include "render/session_scene.hpp"

namespace nbv::station {

/// An operator action's outcome, as the API answers it: an HTTP status (200 done, 400 a bad
/// value, 404 no such thing, 409 not now, 422 a goal the server refuses) and what happened.
struct ActionResult {
    int status = 200;
    std::string message;
    bool ok() const { return status == 200; }
};

/// One image of the model as the views draw it: its points and triangles in its own frame
/// (shared, never changed) and its current pose.
struct SnapshotImage {
    std::string name;
    Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
    bool registered = true;
    std::shared_ptr<const drivers::RecordedScan> scan;
};

/// The model, grid and mission state at one moment, replaced (never changed) as it goes on.
struct StationSnapshot {
    std::uint64_t version = 0;      ///< grows with every publication
    /// Grows only when what the 3D view draws changes (images, poses, robot, doors, paths):
    /// the 3D frames are cached on it.
    std::uint64_t model_version = 0;
    nlohmann::json state;           ///< the mission's part of GET /api/state
    AttributedGrid grid;            ///< indirect attributes up to date
    std::vector<SnapshotImage> images;
    std::vector<SessionDoor> doors;
    std::vector<DrivenPath> paths;
    Pose2 robot{};                  ///< the robot's estimated pose
    /// The mission's robot (its scanner mount places the images' pose markers; the default
    /// robot where a reviewed session has no robot.yaml).
    RobotDescription robot_description;
};

class StationBackend {
public:
    virtual ~StationBackend() = default;
    /// The latest snapshot (never null).
    virtual std::shared_ptr<const StationSnapshot> snapshot() const = 0;
    /// GET /api/state: the snapshot's state with the operator's part (phase, pending decision,
    /// paused) and "version".
    virtual nlohmann::json state() const = 0;
    /// The pending decision's proposal, if any (the grid view draws it).
    virtual std::optional<Proposal> pending() const = 0;
    /// Grows with every change of the state or the snapshot. Blocks until it differs from
    /// `seen`, the timeout passes or the backend shuts down; returns it then.
    virtual std::uint64_t wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) const = 0;
    /// Whether it can be commanded at all (a review cannot).
    virtual bool commandable() const = 0;
    virtual ActionResult approve() = 0;
    /// A view the operator chose: robot at (x, y) in the map, the image at yaw (radians).
    virtual ActionResult override_view(const Pose2& goal) = 0;
    virtual ActionResult decide_door(int door, bool approve) = 0;
    virtual ActionResult pause() = 0;
    virtual ActionResult resume() = 0;
    virtual ActionResult stop() = 0;
    /// Wakes every waiter for good (the server is going down).
    virtual void shut_down() = 0;
};

/// The JSON of a proposal as the page shows it: kind, mode, goal, rating parts, path, reason.
nlohmann::json proposal_json(const Proposal& proposal);
/// The rating the paper's planner uses in `mode` (named as in the state): ExploreFloor's weights
/// in a corridor, else ExploreRoom's.
RatingParams rating_params_for(const std::string& mode);
/// Those weights as the page shows them: w_h, w_u and g(d)'s d_min, d_max, d_r.
nlohmann::json rating_weights_json(const std::string& mode);
/// The doors as the state lists them: id, position, orientation_deg, width_m, used, refused.
nlohmann::json doors_json(const std::vector<SessionDoor>& doors);
/// The attributed grid's geometry as the page needs it to place a click: cell size, the map
/// position of the lower-left corner, columns and rows (the pictures are north up).
nlohmann::json grid_geometry_json(const AttributedGrid& grid);
/// The robot as the state shows it: x, y, yaw_deg and radius_m, the footprint the grid plans with.
nlohmann::json robot_json(const Pose2& robot, const AttributedGrid& grid);
/// The robot's driven paths: each with its waypoints and whether the robot got there.
nlohmann::json paths_json(const std::vector<DrivenPath>& paths);
/// The legend of /api/grid.png: each attribute's name and color (#rrggbb).
nlohmann::json grid_legend_json();

}  // namespace nbv::station
