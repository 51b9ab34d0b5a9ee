#include "nbv/drivers/world/floor.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "nbv/drivers/sim/ray_caster.hpp"

namespace nbv::drivers {
namespace {

constexpr float kHorizontal = 0.95f;  ///< |normal z| of a horizontal surface
constexpr double kLevel_m = 0.02;     ///< levels binned this fine

/// Every surface on the vertical through xy, top to bottom: (z, horizontal).
std::vector<std::pair<float, bool>> vertical_hits(const WorldMesh& world, const Eigen::Vector2d& xy) {
    const RayCaster caster(world);
    const Eigen::AlignedBox3f box = world.bounds();
    std::vector<std::pair<float, bool>> hits;
    Eigen::Vector3f o(static_cast<float>(xy.x()), static_cast<float>(xy.y()), box.max().z() + 1.0f);
    const float bottom = box.min().z() - 1.0f;
    while (o.z() > bottom && hits.size() < 1000) {
        const auto hit = caster.cast(o, -Eigen::Vector3f::UnitZ(), o.z() - bottom);
        if (!hit) break;
        const float z = o.z() - hit->distance_m;
        hits.emplace_back(z, std::abs(hit->normal.z()) > kHorizontal);
        o.z() = z - 1e-3f;
    }
    return hits;
}

std::optional<float> floor_under(const WorldMesh& world, const Eigen::Vector2d& xy, double headroom) {
    const auto hits = vertical_hits(world, xy);
    // From the bottom up: the first horizontal surface with the headroom to the next one above
    // (or nothing above it).
    for (int i = static_cast<int>(hits.size()) - 1; i >= 0; --i) {
        if (!hits[i].second) continue;
        const float above = i > 0 ? hits[i - 1].first : std::numeric_limits<float>::infinity();
        if (above - hits[i].first >= headroom) return hits[i].first;
    }
    return std::nullopt;
}

std::optional<float> largest_level(const WorldMesh& world, double band) {
    const float lowest = world.bounds().min().z();
    std::map<long, double> area;
    for (const auto& t : world.triangles) {
        const Eigen::Vector3f a = world.vertices[t[0]], b = world.vertices[t[1]], c = world.vertices[t[2]];
        const Eigen::Vector3f n = (b - a).cross(c - a);
        const float twice = n.norm();
        if (twice <= 0.0f || n.z() / twice < kHorizontal) continue;  // up-facing horizontal only
        const float z = (a.z() + b.z() + c.z()) / 3.0f;
        if (z - lowest > band) continue;
        area[std::lround(z / kLevel_m)] += 0.5 * twice;
    }
    if (area.empty()) return std::nullopt;
    const auto best = std::max_element(area.begin(), area.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
    return static_cast<float>(best->first * kLevel_m);
}

}  // namespace

FloorEstimate find_floor(const WorldMesh& world, const std::optional<Eigen::Vector2d>& start_xy, const FloorParams& params) {
    if (start_xy) {
        if (const auto z = floor_under(world, *start_xy, params.headroom_m)) return {*z, FloorSource::UnderStart};
    }
    if (const auto z = largest_level(world, params.search_above_lowest_m)) return {*z, FloorSource::LargestLevel};
    return {world.bounds().min().z(), FloorSource::LowestPoint};
}

const char* to_string(FloorSource source) {
    switch (source) {
        case FloorSource::Given: return "given";
        case FloorSource::UnderStart: return "under the start";
        case FloorSource::LargestLevel: return "the largest horizontal surface near the lowest level";
        case FloorSource::LowestPoint: return "the lowest point (no horizontal surface)";
    }
    return "?";
}

}  // namespace nbv::drivers
