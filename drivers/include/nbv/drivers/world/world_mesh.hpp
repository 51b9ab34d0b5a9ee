#pragma once
// A simulated world: triangles in metres, Z up, with a material per triangle. Materials give the
// camera its colors and the scanner its remission.
//
// Remission rule: a material whose name contains "remission" directly followed by a number in
// [0, 1] (for example "whiteboard_remission0.85") has that remission everywhere. Otherwise the
// remission at a point is the Rec. 709 luminance of the surface color there (diffuse color times
// texture), so printed patterns show in the remission as they do for a real laser.
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace nbv::drivers {

struct Material {
    std::string name;
    Eigen::Vector3f diffuse_rgb{0.7f, 0.7f, 0.7f};  ///< linear factors in [0, 1]
    cv::Mat texture_bgr;                            ///< 8-bit, empty when untextured
    std::optional<float> named_remission;

    /// Surface color at texture coordinate uv (repeating), in [0, 1].
    Eigen::Vector3f color_at(const Eigen::Vector2f& uv) const;
    float remission_at(const Eigen::Vector2f& uv) const;
};

/// Parses the naming rule above; nullopt when the name names no remission.
std::optional<float> remission_from_material_name(const std::string& name);
float luminance(const Eigen::Vector3f& rgb);

struct WorldMesh {
    std::vector<Eigen::Vector3f> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<std::array<Eigen::Vector2f, 3>> corner_uv;  ///< per triangle corner
    std::vector<std::uint32_t> material_of_triangle;
    std::vector<Material> materials;

    Eigen::AlignedBox3f bounds() const;
    /// The surface the robot stands on (world_loader finds it: floor.hpp); unset, the lowest
    /// point of the world (meshes made in code with their floor at the bottom).
    std::optional<float> floor_z_m;
    float floor_z() const { return floor_z_m ? *floor_z_m : bounds().min().z(); }
    Eigen::Vector2f uv_at(std::uint32_t triangle, float u, float v) const;

    /// Appends a quad a-b-c-d (counter-clockwise seen from the front) with uv per metre.
    void add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                  const Eigen::Vector3f& d, std::uint32_t material, float uv_per_m);
    /// Appends an axis-aligned box with outward faces.
    void add_box(const Eigen::Vector3f& min, const Eigen::Vector3f& max, std::uint32_t material,
                 float uv_per_m);
};

}  // namespace nbv::drivers
