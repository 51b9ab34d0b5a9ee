#pragma once
// What the station draws, as plain data: colored triangle meshes, line sets and point sets in
// the map frame (metres, Z up), and a camera. Built and tested without GL; the renderer
// (gl_renderer.hpp) is the one place that turns it into pixels.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <string>
#include <vector>

#include "nbv/engine/acquisition/camera_model.hpp"

namespace nbv::station {

struct ColoredMesh {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> colors;  ///< per vertex, [0, 1]
    std::vector<std::uint32_t> indices;   ///< triangles
    std::size_t triangles() const { return indices.size() / 3; }
};

/// Triangles drawn with a picture (an image's camera picture: camera_texture.hpp).
struct TexturedMesh {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector2f> uvs;     ///< per vertex; (0, 0) the picture's top-left corner
    std::vector<std::uint32_t> indices;   ///< triangles
    std::shared_ptr<const RgbImage> texture;
    std::string name;                     ///< the picture's (the image's name), for exports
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
    std::vector<TexturedMesh> textured;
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

/// The cube of side 1 / inv_cell_m holding `p`, as one key (21 bits an axis: +-52 km at 5 cm).
std::uint64_t cube_key(const Eigen::Vector3f& p, double inv_cell_m);

/// Vertex clustering (Rossignac and Borrel): every vertex moves to the mean of the vertices in
/// its cube of side cell_m, with their mean color; triangles that collapse or repeat (the same
/// wall seen in several images) go. Keeps a building's whole model drawable at interactive
/// rates on a CPU renderer.
ColoredMesh cluster_vertices(const ColoredMesh& mesh, double cell_m);

/// The clusters of vertex clustering: each cube's mean position and colour of the vertices in it.
struct VertexClusters {
    double inv_cell_m = 0.0;
    std::unordered_map<std::uint64_t, std::uint32_t> index_of;  ///< cube_key -> cluster
    std::vector<std::uint32_t> cluster_of;                     ///< of each vertex clustered
    std::vector<Eigen::Vector3f> positions, colors;
    /// The cluster of the cube at `p` (one of the clustered vertices' cubes).
    std::uint32_t of(const Eigen::Vector3f& p) const { return index_of.at(cube_key(p, inv_cell_m)); }
};
VertexClusters vertex_clusters(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& colors, double cell_m);
/// `mesh` (the clustered vertices) through its clusters: each corner at its cluster, triangles that
/// collapse or repeat dropped, unused clusters dropped.
ColoredMesh clustered(const ColoredMesh& mesh, const VertexClusters& clusters);
/// A textured mesh through clusters made with its positions among theirs (so that it meets the
/// coloured mesh's triangles without gaps); `uv_of` gives a cluster's picture coordinates.
TexturedMesh clustered(const TexturedMesh& mesh, const VertexClusters& clusters,
                       const std::function<Eigen::Vector2f(const Eigen::Vector3f&)>& uv_of);

/// Views of a scene's bounds: straight down (orthographic, north up), from the south-west
/// corner above (perspective), and from a scanner pose (its forward axis, z of the scanner
/// frame; x is up).
Camera top_camera(const Eigen::AlignedBox3f& bounds, double aspect);
Camera iso_camera(const Eigen::AlignedBox3f& bounds);
Camera scan_camera(const Eigen::Isometry3d& T_map_scanner);

}  // namespace nbv::station
