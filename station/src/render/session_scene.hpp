#pragma once
// A session as something to look at: its registered images in the map frame, textured from
// their camera pictures (session_model.hpp; the model: an unregistered image's points are left out, session_files.hpp's in_model), the
// robot's poses (an arrow at each image, red where it was not registered) and path, the doors with their used flag, and optionally the attributed grid
// as an overlay on the floor; and the grid as a 2D view with a legend. Reads the session's
// files (poses.json, images/, summary.json, grid.yaml, grid_attributes.png, robot.yaml); draws
// nothing.
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "nbv/drivers/io/session_files.hpp"
#include "nbv/engine/robot_description.hpp"
#include "render/scene.hpp"
#include "session_summary.hpp"

namespace nbv::station {

/// The grid's attribute image (north up) and where it lies: the map position of its lower-left
/// corner and metres per pixel.
struct GridPicture {
    cv::Mat bgr;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    double metres_per_pixel = 0.05;
    bool empty() const { return bgr.empty(); }
};

struct SessionContents {
    std::vector<drivers::SessionImage> images;
    std::vector<SessionDoor> doors;  ///< from summary.json; empty without one
    std::vector<DrivenPath> paths;   ///< from summary.json's log (sessions since session 4)
    GridPicture grid;                ///< empty without grid.yaml / grid_attributes.png
    RobotDescription robot;          ///< robot.yaml's; the default robot without one (old sessions)
    /// Each image's camera picture (images/NAME.jpg, RGB); null where it has none.
    std::vector<std::shared_ptr<const RgbImage>> pictures;
};

/// Throws drivers::FileError naming the file for anything missing or malformed (a partial
/// session without summary or grid loads with those parts empty).
SessionContents load_session_contents(const std::filesystem::path& session);

struct SessionSceneOptions {
    bool grid_overlay = false;       ///< the grid's cells as colored quads just above the floor
    bool points = false;             ///< the images as points instead of triangles
    bool textures = true;            ///< the camera pictures on the triangles they show (session_model.hpp); false: vertex colours
    double floor_z_m = 0.0;
    /// Leaves out triangles and points higher than this above the floor (a cutaway, so that
    /// views from above see into the rooms); 0: everything.
    double cut_height_m = 0.0;
    /// Merges the images' triangles by vertex clustering in cubes of this side (0: every
    /// triangle of every image).
    double cluster_cell_m = 0.0;
};

/// What `station render` draws by default: triangles merged in 4 cm cubes, and for views from
/// outside (top, iso) the walls cut at 1.9 m so that the rooms show.
SessionSceneOptions default_view_options(bool from_outside);

Scene session_scene(const SessionContents& session, const SessionSceneOptions& options = {});

/// The robot's path: the driven waypoints where the session's log has them, else straight lines
/// through the image poses. Each piece with whether the robot completed it.
std::vector<DrivenPath> robot_path(const SessionContents& session);

/// The robot's floor position and heading (x, y, yaw) at each image (from the scanner poses and
/// the session's robot's scanner mount).
std::vector<Eigen::Vector3d> robot_poses(const SessionContents& session);

struct SessionRatings;  // session_ratings.hpp

/// The grid as a 2D picture of `size` with a legend, the doors, the robot's path and poses;
/// with `ratings`, the rating heat map over the candidate cells, the best orientations every
/// 0.5 m and the next view.
cv::Mat grid_view(const SessionContents& session, cv::Size size, const SessionRatings* ratings = nullptr);

}  // namespace nbv::station
