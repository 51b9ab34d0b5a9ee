#include "nbv/engine/registration/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nbv {

SphericalRangeImage::SphericalRangeImage(const std::vector<Eigen::Vector3f>& points, double bin_rad)
    : bin_rad_(bin_rad) {
    if (!(bin_rad > 0) || bin_rad > 0.5) throw std::invalid_argument("free space: bin_rad must be in (0, 0.5]");
    azimuth_bins_ = static_cast<int>(std::ceil(2.0 * M_PI / bin_rad));
    elevation_bins_ = static_cast<int>(std::ceil(M_PI / bin_rad));
    range_m_.assign(static_cast<std::size_t>(azimuth_bins_) * elevation_bins_, -1.0f);
    for (const Eigen::Vector3f& p : points) {
        const int k = bin_of(p.cast<double>());
        if (k < 0) continue;
        const float r = p.norm();
        float& slot = range_m_[k];
        if (slot < 0 || r < slot) slot = r;
    }
}

int SphericalRangeImage::bin_of(const Eigen::Vector3d& p) const {
    const double r = p.norm();
    if (!(r > 1e-6)) return -1;
    const double azimuth = std::atan2(p.y(), p.x()) + M_PI;                      // [0, 2 pi]
    const double elevation = std::asin(std::clamp(p.z() / r, -1.0, 1.0)) + 0.5 * M_PI;  // [0, pi]
    const int a = std::min(azimuth_bins_ - 1, static_cast<int>(azimuth / bin_rad_));
    const int e = std::min(elevation_bins_ - 1, static_cast<int>(elevation / bin_rad_));
    return e * azimuth_bins_ + a;
}

float SphericalRangeImage::range_m(const Eigen::Vector3d& p) const {
    if (range_m_.empty()) return -1.0f;
    const int k = bin_of(p);
    return k < 0 ? -1.0f : range_m_[k];
}

FreeSpaceViolation free_space_violation(const SurfelCloud& source, const Eigen::Isometry3d& T_map_source,
                                        const std::vector<FreeSpaceReference>& references,
                                        const FreeSpaceCheckParams& params) {
    std::vector<Eigen::Isometry3d> T_ref_source;
    for (const FreeSpaceReference& ref : references) {
        T_ref_source.push_back(ref.T_map_reference.inverse() * T_map_source);
    }
    FreeSpaceViolation out;
    const std::size_t stride = static_cast<std::size_t>(std::max(1, params.point_stride));
    const double min_cos = std::cos(params.max_incidence_rad);
    for (std::size_t i = 0; i < source.size(); i += stride) {
        const Eigen::Vector3d p = source.points[i].cast<double>();
        const Eigen::Vector3d n = source.normals[i].cast<double>();
        bool seen = false, violates = false;
        for (std::size_t k = 0; k < references.size() && !violates; ++k) {
            const Eigen::Vector3d q = T_ref_source[k] * p;
            const double r = q.norm();
            // Seen at a grazing angle, one bin spans a long stretch of range along the surface:
            // r * bin * tan(incidence) (the bin's diagonal). Too grazing: not judged.
            const double cos_incidence = std::abs((T_ref_source[k].linear() * n).dot(q)) / std::max(r, 1e-9);
            if (cos_incidence < min_cos) continue;
            const float range = references[k].image->range_m(q);
            if (range < 0) continue;
            seen = true;
            const double tan_incidence = std::sqrt(1.0 - cos_incidence * cos_incidence) / cos_incidence;
            const double spread = r * std::sqrt(2.0) * params.bin_rad * tan_incidence;
            violates = r < range - params.margin_m - params.margin_per_m * range - spread;
        }
        out.checked += seen;
        out.violating += violates;
    }
    return out;
}

}  // namespace nbv
