#pragma once
// Reading recorded scans: 3DTK/slam6d (.3d + .pose), PCD (ascii, binary, binary_compressed) and
// PLY (ascii, binary little endian). Every reader returns points in our frame: right-handed,
// metres, Z up, in the sensor's frame. Bad files throw FileError naming the file and the line
// (or, for binary data, the header line that announced it).
//
// Conversions:
// - 3DTK: points and poses are in centimetres in a left-handed frame (x right, y up, z forward).
//   A 3DTK point (x, y, z) is (z, -x, y) / 100 in ours: C = [0 0 1; -1 0 0; 0 1 0], det C = -1.
//   Its pose file holds the translation (cm) and Euler angles (deg) theta_x, theta_y, theta_z of
//   R = Rx(theta_x) Ry(theta_y) Rz(theta_z) (slam6d's EulerToMatrix4); in ours the pose is
//   R' = C R C^T (a proper rotation again) and t' = C t / 100. Points nearer than 0.2 m (no
//   return) or beyond 30 m (the 32.76 m clip value) are dropped as invalid.
// - PCD and PLY: already metres in a right-handed frame; taken as they are. "intensity" or
//   "remission" becomes remission (divided by the largest value where that exceeds 1).
//   NaN coordinates mark missing points in organised PCD clouds (height > 1) and are dropped
//   there; anywhere else a NaN is an error.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv::drivers {

enum class RecordedFormat { ThreeDtk, Pcd, Ply };

/// "3dtk", "pcd" or "ply"; throws FileError otherwise.
RecordedFormat recorded_format_from_name(const std::string& name);
const char* recorded_format_name(RecordedFormat format);

struct RecordedScan {
    std::string name;                      ///< file stem, e.g. scan000
    std::vector<Eigen::Vector3f> points;   ///< sensor frame, ours
    std::vector<Eigen::Vector3f> normals;  ///< empty unless the file has them
    std::vector<float> remission;          ///< empty unless the file has them; [0, 1]
    std::vector<Rgb8> colors;              ///< empty unless the file has them
    std::vector<Eigen::Vector3i> triangles;///< PLY faces (polygons as fans); empty otherwise
    /// The pose the file states (3DTK .pose, PCD VIEWPOINT when not the identity).
    std::optional<Eigen::Isometry3d> T_map_scan;
    std::size_t dropped = 0;               ///< invalid points left out
};

/// scanNNN.3d and, when it exists, scanNNN.pose beside it.
RecordedScan read_3dtk_scan(const std::filesystem::path& scan_file);
RecordedScan read_pcd(const std::filesystem::path& path);
RecordedScan read_ply(const std::filesystem::path& path);
/// Checks the extension against the format (.3d, .pcd, .ply) and reads.
RecordedScan read_recorded_scan(const std::filesystem::path& path, RecordedFormat format);

/// The scan files of `format` in `dir`, sorted by name; throws FileError if there are none.
std::vector<std::filesystem::path> list_recorded_scans(const std::filesystem::path& dir,
                                                       RecordedFormat format);

/// 3DTK's pose conversion (see above), exposed for tests: translation [cm], angles [deg].
Eigen::Isometry3d pose_from_3dtk(const Eigen::Vector3d& t_cm, const Eigen::Vector3d& euler_deg);
Eigen::Vector3f point_from_3dtk(const Eigen::Vector3d& p_cm);

}  // namespace nbv::drivers
