#pragma once
// Writing triangulated depth images: PLY (binary little endian, with faces) and PCD (binary,
// points only; PCL's field names). Files are written to a temporary name beside the target and
// renamed when complete, so a failed write never leaves a half-written file.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv::drivers {

class FileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class ScanFileFormat { Ply, Pcd };

/// The format named by the file's extension (.ply or .pcd); throws FileError otherwise.
ScanFileFormat scan_format_from_extension(const std::filesystem::path& path);

/// Writes `mesh` transformed by T_frame_scanner (vertices and normals).
void write_scan(const std::filesystem::path& path, const ScanMesh& mesh,
                const Eigen::Isometry3d& T_frame_scanner);

/// Writes `content` to `path` through a temporary file and a rename.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// A small file a session may hold (summary.json, grid.yaml): its content, or nullopt where
/// nothing is at `path`. Throws FileError naming it where something is there that is no
/// regular file (a directory, a FIFO, a loop of symbolic links), empty, or unreadable.
std::optional<std::string> read_optional_file(const std::filesystem::path& path);

}  // namespace nbv::drivers
