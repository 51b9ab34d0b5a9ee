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
    for (const auto& l : lines) for (const auto& p : l.positions) box.extend(p);
    for (const auto& s : points) for (const auto& p : s.positions) box.extend(p);
    return box;
}

std::size_t Scene::triangles() const {
    std::size_t n = 0;
    for (const auto& m : meshes) n += m.triangles();
    return n;
}

ColoredMesh cluster_vertices(const ColoredMesh& mesh, double cell_m) {
    if (!(cell_m > 0)) return mesh;
    struct Cluster {
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        Eigen::Vector3d color = Eigen::Vector3d::Zero();
        int count = 0;
    };
    std::unordered_map<std::uint64_t, std::uint32_t> index_of;
    std::vector<Cluster> clusters;
    std::vector<std::uint32_t> cluster_of(mesh.positions.size());
    const double inv = 1.0 / cell_m;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const Eigen::Vector3f& p = mesh.positions[i];
        // 21 bits per axis: +-52 km at 5 cm, more than any building.
        const auto key_of = [&](float v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv)) + (1 << 20)) & 0x1FFFFF; };
        const std::uint64_t key = key_of(p.x()) | key_of(p.y()) << 21 | key_of(p.z()) << 42;
        const auto [it, added] = index_of.try_emplace(key, static_cast<std::uint32_t>(clusters.size()));
        if (added) clusters.emplace_back();
        Cluster& c = clusters[it->second];
        c.position += p.cast<double>(), c.color += mesh.colors[i].cast<double>(), ++c.count;
        cluster_of[i] = it->second;
    }
    ColoredMesh out;
    out.positions.reserve(clusters.size());
    out.colors.reserve(clusters.size());
    for (const Cluster& c : clusters) {
        out.positions.push_back((c.position / c.count).cast<float>());
        out.colors.push_back((c.color / c.count).cast<float>());
    }
    struct TriangleHash {
        std::size_t operator()(const std::array<std::uint32_t, 3>& t) const {
            std::uint64_t h = t[0];
            h = h * 0x9E3779B97F4A7C15ull + t[1];
            h = h * 0x9E3779B97F4A7C15ull + t[2];
            return static_cast<std::size_t>(h ^ (h >> 29));
        }
    };
    std::unordered_set<std::array<std::uint32_t, 3>, TriangleHash> seen;  // sorted clusters: one each
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        std::array<std::uint32_t, 3> v = {cluster_of[mesh.indices[t]], cluster_of[mesh.indices[t + 1]],
                                          cluster_of[mesh.indices[t + 2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
        std::array<std::uint32_t, 3> sorted = v;
        std::sort(sorted.begin(), sorted.end());
        if (!seen.insert(sorted).second) continue;
        out.indices.insert(out.indices.end(), v.begin(), v.end());
    }
    // Clusters left without a triangle go: every vertex is used.
    std::vector<std::uint32_t> renumber(out.positions.size(), UINT32_MAX);
    ColoredMesh used;
    for (std::uint32_t& i : out.indices) {
        if (renumber[i] == UINT32_MAX) {
            renumber[i] = static_cast<std::uint32_t>(used.positions.size());
            used.positions.push_back(out.positions[i]);
            used.colors.push_back(out.colors[i]);
        }
        i = renumber[i];
    }
    used.indices = std::move(out.indices);
    return used;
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
