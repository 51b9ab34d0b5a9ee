#pragma once
// What the station draws, as plain data: colored triangle meshes, line sets and point sets in
// the map frame (metres, Z up), and a camera. Built and tested without GL; the renderer
// (gl_renderer.hpp) is the one place that turns it into pixels.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace nbv::station {

struct ColoredMesh {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> colors;  ///< per vertex, [0, 1]
    std::vector<std::uint32_t> indices;   ///< triangles
    std::size_t triangles() const { return indices.size() / 3; }
};

/// Line segments: positions[2k] -> positions[2k + 1].
struct LineSet {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> colors;
    void add(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& color);
};

struct PointSet {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> colors;
    float size_px = 2.0f;
};

struct Scene {
    std::vector<ColoredMesh> meshes;
    std::vector<LineSet> lines;
    std::vector<PointSet> points;
    Eigen::Vector3f background{0.12f, 0.13f, 0.15f};
    /// Of everything in it; empty when the scene is.
    Eigen::AlignedBox3f bounds() const;
    std::size_t triangles() const;
};

struct Camera {
    Eigen::Vector3d eye{0, 0, 10};
    Eigen::Vector3d target{0, 0, 0};
    Eigen::Vector3d up{0, 1, 0};
    double fov_y_rad = 0.87;       ///< 50 deg (perspective)
    bool orthographic = false;
    double ortho_height_m = 10.0;  ///< the view's height at the target (orthographic)
    double near_m = 0.05;
    double far_m = 200.0;

    Eigen::Matrix4f view() const;  ///< map -> camera (OpenGL: looking down -z)
    Eigen::Matrix4f projection(double aspect) const;

    /// Camera moves an operator makes: about the target (yaw around Z, pitch), along the view
    /// (zoom: a factor on the distance, or on the height when orthographic), and across it.
    void orbit(double yaw_rad, double pitch_rad);
    void zoom(double factor);
    void pan(double right_m, double up_m);
};

/// Vertex clustering (Rossignac and Borrel): every vertex moves to the mean of the vertices in
/// its cube of side cell_m, with their mean color; triangles that collapse or repeat (the same
/// wall seen in several images) go. Keeps a building's whole model drawable at interactive
/// rates on a CPU renderer.
ColoredMesh cluster_vertices(const ColoredMesh& mesh, double cell_m);

/// Views of a scene's bounds: straight down (orthographic, north up), from the south-west
/// corner above (perspective), and from a scanner pose (its forward axis, z of the scanner
/// frame; x is up).
Camera top_camera(const Eigen::AlignedBox3f& bounds, double aspect);
Camera iso_camera(const Eigen::AlignedBox3f& bounds);
Camera scan_camera(const Eigen::Isometry3d& T_map_scanner);

}  // namespace nbv::station
