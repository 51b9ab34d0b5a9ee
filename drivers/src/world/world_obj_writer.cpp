#include "nbv/drivers/world/world_obj_writer.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "nbv/drivers/io/scan_files.hpp"

namespace nbv::drivers {
namespace {

std::string format(const char* fmt, double a, double b, double c) {
    char buffer[128];
    std::snprintf(buffer, sizeof(buffer), fmt, a, b, c);
    return buffer;
}

}  // namespace

void write_world_obj(const std::filesystem::path& dir, const std::string& name,
                     const WorldMesh& world) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw FileError("cannot create '" + dir.string() + "': " + ec.message());

    std::string mtl = "# nbv-station world materials\n";
    for (const Material& m : world.materials) {
        mtl += "\nnewmtl " + m.name + "\n";
        mtl += format("Kd %.4f %.4f %.4f\n", m.diffuse_rgb.x(), m.diffuse_rgb.y(), m.diffuse_rgb.z());
        mtl += "Ka 0 0 0\nKs 0 0 0\nillum 1\n";
        if (!m.texture_bgr.empty()) {
            const std::string texture = m.name + ".png";
            if (!cv::imwrite((dir / texture).string(), m.texture_bgr)) {
                throw FileError("cannot write texture '" + (dir / texture).string() + "'");
            }
            mtl += "map_Kd " + texture + "\n";
        }
    }
    write_file_atomically(dir / (name + ".mtl"), mtl);

    std::string obj = "# nbv-station world; metres, Y up (assimp convention)\nmtllib " + name +
                      ".mtl\n";
    for (const auto& v : world.vertices) obj += format("v %.4f %.4f %.4f\n", v.x(), v.z(), -v.y());
    for (const auto& corners : world.corner_uv) {
        for (const auto& uv : corners) {
            char buffer[64];
            std::snprintf(buffer, sizeof(buffer), "vt %.4f %.4f\n", uv.x(), uv.y());
            obj += buffer;
        }
    }
    std::uint32_t current = static_cast<std::uint32_t>(-1);
    for (std::size_t t = 0; t < world.triangles.size(); ++t) {
        if (world.material_of_triangle[t] != current) {
            current = world.material_of_triangle[t];
            obj += "usemtl " + world.materials[current].name + "\n";
        }
        const auto& tri = world.triangles[t];
        const std::size_t vt = 3 * t + 1;
        obj += "f " + std::to_string(tri[0] + 1) + "/" + std::to_string(vt) + " " +
               std::to_string(tri[1] + 1) + "/" + std::to_string(vt + 1) + " " +
               std::to_string(tri[2] + 1) + "/" + std::to_string(vt + 2) + "\n";
    }
    write_file_atomically(dir / (name + ".obj"), obj);
}

}  // namespace nbv::drivers
