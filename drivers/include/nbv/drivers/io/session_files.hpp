#pragma once
// A session on disk: `poses.json` (each image's name and T_map_scan, a row-major 4 x 4 list in
// metres, plus whether it was registered) and `model.ply` (the merged model in the map frame).
//
//   {"format": "nbv-session-poses", "version": 1,
//    "scans": [{"name": "scan000", "T_map_scan": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
//               "registered": true}, ...]}
//
// Exploration sessions write the same file. Files are replaced atomically.
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"

namespace nbv::drivers {

struct SessionPose {
    std::string name;
    Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
    bool registered = true;
    std::string failure;  ///< why not, where not registered
};

std::string poses_json(const std::vector<SessionPose>& poses);
void write_poses_json(const std::filesystem::path& path, const std::vector<SessionPose>& poses);
/// Throws FileError naming the file (and the line of a syntax error) for anything malformed:
/// not JSON, missing fields, not 16 finite numbers, a last row other than 0 0 0 1, or a
/// rotation that is not orthonormal.
std::vector<SessionPose> read_poses_json(const std::filesystem::path& path);

/// A session's images with their poses: SESSION/poses.json and SESSION/images/NAME.ply (each in
/// its scanner frame). Throws FileError naming what is missing or corrupt.
struct SessionImage {
    SessionPose pose;
    RecordedScan scan;
};
std::vector<SessionImage> read_session_images(const std::filesystem::path& session);

/// The model: the registered images' points moved into the map frame (with colors and
/// remission where present). An image whose registration failed holds only its odometry guess,
/// and its points there would draw walls where there are none: it stays in the session, out of
/// the model, as it stays out of the planner's grid.
ScanMesh session_model_points(const std::vector<SessionImage>& images);
/// Whether session_model_points takes the image's points (evaluate counts them per image by it).
inline bool in_model(const SessionImage& image) { return image.pose.registered; }

/// Writes surfels as a PLY point cloud (positions, normals, colors, remission as intensity).
void write_surfels(const std::filesystem::path& path, const SurfelCloud& cloud);

}  // namespace nbv::drivers
