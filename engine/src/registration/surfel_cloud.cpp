#include "nbv/engine/registration/surfel_cloud.hpp"

#include <cmath>

#include "nbv/engine/registration/point_normals.hpp"
#include "nbv/engine/registration/voxel_hash.hpp"

namespace nbv {

void SurfelCloud::reserve(std::size_t n) {
    points.reserve(n), normals.reserve(n), remission.reserve(n), color.reserve(n), weight.reserve(n);
}

void SurfelCloud::push_back(const Eigen::Vector3f& p, const Eigen::Vector3f& n, float r,
                            const Eigen::Vector3f& c, float w) {
    points.push_back(p), normals.push_back(n), remission.push_back(r), color.push_back(c);
    weight.push_back(w);
}

void SurfelCloud::append(const SurfelCloud& other, const Eigen::Isometry3d& T_this_other) {
    const Eigen::Isometry3f T = T_this_other.cast<float>();
    const double n_this = static_cast<double>(size()), n_other = static_cast<double>(other.size());
    if (n_this + n_other > 0) {
        noise_m = std::sqrt((n_this * noise_m * noise_m + n_other * other.noise_m * other.noise_m) /
                            (n_this + n_other));
    }
    reserve(size() + other.size());
    for (std::size_t i = 0; i < other.size(); ++i) {
        push_back(T * other.points[i], T.linear() * other.normals[i], other.remission[i],
                  other.color[i], other.weight[i]);
    }
}

SurfelCloud surfels_from_mesh(const ScanMesh& mesh) {
    SurfelCloud cloud;
    cloud.reserve(mesh.size());
    cloud.noise_m = surface_noise_m(mesh.vertices);
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        const Eigen::Vector3f c(mesh.colors[v][0], mesh.colors[v][1], mesh.colors[v][2]);
        cloud.push_back(mesh.vertices[v], mesh.normals[v], mesh.remission[v], c / 255.0f, 1.0f);
    }
    return cloud;
}

SurfelCloud voxel_downsample(const SurfelCloud& cloud, double voxel_m) {
    std::vector<std::uint64_t> keys;
    const std::vector<std::uint32_t> order = order_by_voxel(cloud.points, voxel_m, keys);
    SurfelCloud out;
    out.noise_m = cloud.noise_m;
    for (std::size_t k = 0; k < order.size();) {
        std::size_t end = k;
        Eigen::Vector3f p = Eigen::Vector3f::Zero(), n = Eigen::Vector3f::Zero();
        Eigen::Vector3f c = Eigen::Vector3f::Zero();
        float r = 0, w = 0;
        // Normals face the scanner; flip any that disagree with the first known one before
        // averaging. Unknown (zero) normals add nothing: a voxel of only those is left out.
        Eigen::Vector3f n0 = Eigen::Vector3f::Zero();
        for (std::size_t j = k; j < order.size() && keys[order[j]] == keys[order[k]] && n0.isZero(); ++j) {
            n0 = cloud.normals[order[j]];
        }
        while (end < order.size() && keys[order[end]] == keys[order[k]]) {
            const std::uint32_t i = order[end++];
            const float wi = cloud.weight[i];
            p += wi * cloud.points[i], c += wi * cloud.color[i], r += wi * cloud.remission[i];
            n += wi * (cloud.normals[i].dot(n0) < 0 ? -cloud.normals[i] : cloud.normals[i]);
            w += wi;
        }
        if (n.norm() > 1e-6f) out.push_back(p / w, n.normalized(), r / w, c / w, w);
        k = end;
    }
    return out;
}

}  // namespace nbv
