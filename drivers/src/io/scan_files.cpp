#include "nbv/drivers/io/scan_files.hpp"

#include "parse_support.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace nbv::drivers {
namespace {

template <typename T>
void put(std::string& out, T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

std::string ply_content(const ScanMesh& mesh, const Eigen::Isometry3f& T) {
    std::ostringstream header;
    header << "ply\nformat binary_little_endian 1.0\n"
           << "comment nbv-station depth image; metres, Z up\n"
           << "element vertex " << mesh.size() << "\n"
           << "property float x\nproperty float y\nproperty float z\n"
           << "property float nx\nproperty float ny\nproperty float nz\n"
           << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
           << "property float intensity\n"
           << "element face " << mesh.triangles.size() << "\n"
           << "property list uchar int vertex_indices\nend_header\n";
    std::string out = header.str();
    out.reserve(out.size() + mesh.size() * 31 + mesh.triangles.size() * 13);
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        const Eigen::Vector3f p = T * mesh.vertices[v];
        const Eigen::Vector3f n = T.linear() * mesh.normals[v];
        for (int k = 0; k < 3; ++k) put(out, p[k]);
        for (int k = 0; k < 3; ++k) put(out, n[k]);
        for (int k = 0; k < 3; ++k) put(out, mesh.colors[v][k]);
        put(out, mesh.remission[v]);
    }
    for (const auto& t : mesh.triangles) {
        put(out, static_cast<std::uint8_t>(3));
        for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(t[k]));
    }
    return out;
}

std::string pcd_content(const ScanMesh& mesh, const Eigen::Isometry3f& T) {
    std::ostringstream header;
    header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
           << "FIELDS x y z rgb intensity normal_x normal_y normal_z\n"
           << "SIZE 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F\nCOUNT 1 1 1 1 1 1 1 1\n"
           << "WIDTH " << mesh.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
           << "POINTS " << mesh.size() << "\nDATA binary\n";
    std::string out = header.str();
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        const Eigen::Vector3f p = T * mesh.vertices[v];
        const Eigen::Vector3f n = T.linear() * mesh.normals[v];
        for (int k = 0; k < 3; ++k) put(out, p[k]);
        const std::uint32_t rgb = (std::uint32_t{mesh.colors[v][0]} << 16) |
                                  (std::uint32_t{mesh.colors[v][1]} << 8) | mesh.colors[v][2];
        put(out, rgb);  // PCL packs rgb into the bytes of a float
        put(out, mesh.remission[v]);
        for (int k = 0; k < 3; ++k) put(out, n[k]);
    }
    return out;
}

}  // namespace

ScanFileFormat scan_format_from_extension(const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    if (ext == ".ply" || ext == ".PLY") return ScanFileFormat::Ply;
    if (ext == ".pcd" || ext == ".PCD") return ScanFileFormat::Pcd;
    throw FileError("output '" + path.string() + "': unknown extension '" + ext +
                    "' (use .ply or .pcd)");
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
    std::filesystem::path tmp = path;
    tmp += ".partial";
    const auto fail = [&](const std::string& what, int err) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        return FileError(what + " '" + path.string() + "': " + std::strerror(err));
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw fail("cannot write", errno);
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int err = n < 0 ? errno : EIO;
            ::close(fd);
            throw fail("writing", err);
        }
        done += static_cast<std::size_t>(n);
    }
    // On the disk before the rename: a power cut after it finds the whole new file, never an
    // empty one under the old name.
    if (::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        throw fail("flushing", err);
    }
    ::close(fd);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw FileError("cannot write '" + path.string() + "': " + ec.message());
    }
}

void write_scan(const std::filesystem::path& path, const ScanMesh& mesh,
                const Eigen::Isometry3d& T_frame_scanner) {
    const ScanFileFormat format = scan_format_from_extension(path);
    const Eigen::Isometry3f T = T_frame_scanner.cast<float>();
    write_file_atomically(path, format == ScanFileFormat::Ply ? ply_content(mesh, T)
                                                              : pcd_content(mesh, T));
}

std::optional<std::string> read_optional_file(const std::filesystem::path& path) {
    std::error_code ec;  // (not following links: a loop of them is something there, unreadably)
    if (std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::not_found) return std::nullopt;
    return parse::read_all(path);  // or why it cannot be read
}

}  // namespace nbv::drivers
