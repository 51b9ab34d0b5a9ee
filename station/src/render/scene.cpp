#include "render/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace nbv::station {

void LineSet::add(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& color) {
    positions.push_back(a), positions.push_back(b);
    colors.push_back(color), colors.push_back(color);
}

Eigen::AlignedBox3f Scene::bounds() const {
    Eigen::AlignedBox3f box;
    for (const auto& m : meshes) for (const auto& p : m.positions) box.extend(p);
    for (const auto& m : textured) for (const auto& p : m.positions) box.extend(p);
    for (const auto& l : lines) for (const auto& p : l.positions) box.extend(p);
    for (const auto& s : points) for (const auto& p : s.positions) box.extend(p);
    return box;
}

std::size_t Scene::triangles() const {
    std::size_t n = 0;
    for (const auto& m : meshes) n += m.triangles();
    for (const auto& m : textured) n += m.triangles();
    return n;
}

std::uint64_t cube_key(const Eigen::Vector3f& p, double inv_cell_m) {
    const auto key_of = [&](float v) {
        return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv_cell_m)) + (1 << 20)) & 0x1FFFFF;
    };
    return key_of(p.x()) | key_of(p.y()) << 21 | key_of(p.z()) << 42;
}

VertexClusters vertex_clusters(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& colors, double cell_m) {
    VertexClusters out;
    out.inv_cell_m = 1.0 / cell_m;
    std::vector<Eigen::Vector3d> position_sum, color_sum;
    std::vector<int> count;
    out.cluster_of.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const auto [it, added] = out.index_of.try_emplace(cube_key(positions[i], out.inv_cell_m), static_cast<std::uint32_t>(count.size()));
        if (added) position_sum.emplace_back(Eigen::Vector3d::Zero()), color_sum.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
        const std::uint32_t c = it->second;
        position_sum[c] += positions[i].cast<double>(), color_sum[c] += colors[i].cast<double>(), ++count[c];
        out.cluster_of[i] = c;
    }
    for (std::size_t c = 0; c < count.size(); ++c) {
        out.positions.push_back((position_sum[c] / count[c]).cast<float>());
        out.colors.push_back((color_sum[c] / count[c]).cast<float>());
    }
    return out;
}

namespace {

// The triangles in cluster numbers (`cluster(i)` of vertex i), those that collapse (two corners
// in one cluster) or repeat (the same three clusters) dropped; then renumbered to the clusters
// they use, in order of first use (`used` takes those clusters).
template <typename ClusterOf>
std::vector<std::uint32_t> merged_triangles(const std::vector<std::uint32_t>& indices, ClusterOf&& cluster, std::vector<std::uint32_t>& used) {
    struct TriangleHash {
        std::size_t operator()(const std::array<std::uint32_t, 3>& t) const {
            std::uint64_t h = t[0];
            h = h * 0x9E3779B97F4A7C15ull + t[1];
            h = h * 0x9E3779B97F4A7C15ull + t[2];
            return static_cast<std::size_t>(h ^ (h >> 29));
        }
    };
    std::unordered_set<std::array<std::uint32_t, 3>, TriangleHash> seen;  // sorted clusters: one each
    std::unordered_map<std::uint32_t, std::uint32_t> renumber;
    std::vector<std::uint32_t> out;
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const std::array<std::uint32_t, 3> v = {cluster(indices[t]), cluster(indices[t + 1]), cluster(indices[t + 2])};
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
        std::array<std::uint32_t, 3> sorted = v;
        std::sort(sorted.begin(), sorted.end());
        if (!seen.insert(sorted).second) continue;
        for (const std::uint32_t c : v) {
            const auto [it, added] = renumber.try_emplace(c, static_cast<std::uint32_t>(used.size()));
            if (added) used.push_back(c);
            out.push_back(it->second);
        }
    }
    return out;
}

}  // namespace

ColoredMesh clustered(const ColoredMesh& mesh, const VertexClusters& clusters) {
    ColoredMesh out;
    std::vector<std::uint32_t> used;
    out.indices = merged_triangles(mesh.indices, [&](std::uint32_t i) { return clusters.cluster_of[i]; }, used);
    for (const std::uint32_t c : used) out.positions.push_back(clusters.positions[c]), out.colors.push_back(clusters.colors[c]);
    return out;
}

TexturedMesh clustered(const TexturedMesh& mesh, const VertexClusters& clusters,
                       const std::function<Eigen::Vector2f(const Eigen::Vector3f&)>& uv_of) {
    TexturedMesh out;
    out.texture = mesh.texture, out.name = mesh.name;
    std::vector<std::uint32_t> used;
    out.indices = merged_triangles(mesh.indices, [&](std::uint32_t i) { return clusters.of(mesh.positions[i]); }, used);
    for (const std::uint32_t c : used) out.positions.push_back(clusters.positions[c]), out.uvs.push_back(uv_of(clusters.positions[c]));
    return out;
}

ColoredMesh cluster_vertices(const ColoredMesh& mesh, double cell_m) {
    if (!(cell_m > 0)) return mesh;
    return clustered(mesh, vertex_clusters(mesh.positions, mesh.colors, cell_m));
}

Eigen::Matrix4f Camera::view() const {
    const Eigen::Vector3d f = (target - eye).normalized();
    const Eigen::Vector3d s = f.cross(up).normalized();
    const Eigen::Vector3d u = s.cross(f);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<1, 3>(0, 0) = s.transpose();
    m.block<1, 3>(1, 0) = u.transpose();
    m.block<1, 3>(2, 0) = -f.transpose();
    m(0, 3) = -s.dot(eye), m(1, 3) = -u.dot(eye), m(2, 3) = f.dot(eye);
    return m.cast<float>();
}

Eigen::Matrix4f Camera::projection(double aspect) const {
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    const double n = near_m, f = far_m;
    if (orthographic) {
        const double h = 0.5 * ortho_height_m, w = h * aspect;
        p(0, 0) = 1.0 / w, p(1, 1) = 1.0 / h, p(2, 2) = -2.0 / (f - n), p(2, 3) = -(f + n) / (f - n), p(3, 3) = 1.0;
    } else {
        const double t = 1.0 / std::tan(0.5 * fov_y_rad);
        p(0, 0) = t / aspect, p(1, 1) = t, p(2, 2) = -(f + n) / (f - n), p(2, 3) = -2.0 * f * n / (f - n), p(3, 2) = -1.0;
    }
    return p.cast<float>();
}

void Camera::orbit(double yaw_rad, double pitch_rad) {
    Eigen::Vector3d d = eye - target;
    const double r = d.norm();
    double yaw = std::atan2(d.y(), d.x()) + yaw_rad;
    double pitch = std::asin(std::clamp(d.z() / std::max(r, 1e-9), -1.0, 1.0)) + pitch_rad;
    pitch = std::clamp(pitch, -1.55, 1.55);  // never through the pole: up stays Z
    eye = target + r * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    up = Eigen::Vector3d::UnitZ();
}

void Camera::zoom(double factor) {
    if (!(factor > 0)) return;
    if (orthographic) {
        ortho_height_m *= factor;
    } else {
        eye = target + factor * (eye - target);
    }
}

void Camera::pan(double right_m, double up_m) {
    const Eigen::Vector3d f = (target - eye).normalized();
    const Eigen::Vector3d s = f.cross(up).normalized();
    const Eigen::Vector3d u = s.cross(f);
    const Eigen::Vector3d move = right_m * s + up_m * u;
    eye += move, target += move;
}

Camera top_camera(const Eigen::AlignedBox3f& bounds, double aspect) {
    Camera c;
    const Eigen::Vector3d centre = bounds.center().cast<double>();
    const Eigen::Vector3d size = bounds.sizes().cast<double>();
    c.orthographic = true;
    c.target = centre;
    c.eye = centre + Eigen::Vector3d(0, 0, size.z() + 10.0);
    c.up = Eigen::Vector3d::UnitY();
    c.ortho_height_m = 1.05 * std::max(size.y(), size.x() / std::max(aspect, 1e-6));
    c.far_m = size.z() + 30.0;
    return c;
}

Camera iso_camera(const Eigen::AlignedBox3f& bounds) {
    Camera c;
    const Eigen::Vector3d centre = bounds.center().cast<double>();
    const double r = 0.5 * bounds.sizes().cast<double>().norm();
    c.target = centre;
    // From the south-west, 35 deg above the horizon, far enough for the bounds' sphere.
    const double distance = r / std::sin(0.5 * c.fov_y_rad) * 0.9;
    const double pitch = 35.0 * M_PI / 180.0, yaw = -135.0 * M_PI / 180.0;
    c.eye = centre + distance * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    c.up = Eigen::Vector3d::UnitZ();
    c.far_m = distance + 4 * r;
    return c;
}

Camera scan_camera(const Eigen::Isometry3d& T) {
    Camera c;
    c.eye = T.translation();
    c.target = c.eye + T.linear().col(2);
    c.up = T.linear().col(0);
    c.fov_y_rad = 70.0 * M_PI / 180.0;
    c.near_m = 0.1;
    c.far_m = 50.0;
    return c;
}

}  // namespace nbv::station
