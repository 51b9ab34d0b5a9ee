#include "nbv/drivers/sim/model_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "nbv/drivers/sim/obstacle_map.hpp"
#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/engine/math/parallel.hpp"

namespace nbv::drivers {
namespace {

struct CellKey {
    std::int64_t x, y, z;
    bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
    std::size_t operator()(const CellKey& k) const {
        return static_cast<std::size_t>((k.x * 73856093) ^ (k.y * 19349663) ^ (k.z * 83492791));
    }
};

/// Points in cubes of `cell`: the nearest point within `cell` of a query, exactly.
class PointIndex {
public:
    PointIndex(const std::vector<Eigen::Vector3f>& points, double cell) : points_(points), cell_(cell) {
        for (std::uint32_t i = 0; i < points.size(); ++i) cells_[key(points[i])].push_back(i);
    }
    /// Distance to the nearest point, or `cap` when none is nearer: shells of cells around q's
    /// are searched outwards until no farther shell can hold a nearer point (a point r + 1 cells
    /// away along an axis is at least r cells' width away).
    double nearest(const Eigen::Vector3f& q, double cap) const {
        double best = cap;
        const CellKey k = key(q);
        for (int r = 0; r * cell_ < best; ++r) {
            visit_shell(k, r, [&](std::uint32_t i) { best = std::min(best, static_cast<double>((points_[i] - q).norm())); });
        }
        return best;
    }
    /// The lowest index of the points within `distance` (< `cell`) of q; points.size() if none.
    std::size_t first_within(const Eigen::Vector3f& q, double distance) const {
        std::size_t first = points_.size();
        visit(q, 1, [&](std::uint32_t i) {
            if (i < first && (points_[i] - q).norm() <= distance) first = i;
        });
        return first;
    }

private:
    /// Calls f(index) for every point in the cells within `rings` of q's.
    template <typename F>
    void visit(const Eigen::Vector3f& q, int rings, F&& f) const {
        const CellKey k = key(q);
        for (int r = 0; r <= rings; ++r) visit_shell(k, r, f);
    }
    /// Calls f(index) for every point in the cells exactly r cells from k (Chebyshev distance).
    template <typename F>
    void visit_shell(const CellKey& k, int r, F&& f) const {
        for (int dz = -r; dz <= r; ++dz)
            for (int dy = -r; dy <= r; ++dy) {
                const bool inner = std::abs(dz) < r && std::abs(dy) < r;  // only the two x faces
                for (int dx = -r; dx <= r; dx += inner ? 2 * r : 1) {
                    const auto it = cells_.find({k.x + dx, k.y + dy, k.z + dz});
                    if (it != cells_.end()) {
                        for (std::uint32_t i : it->second) f(i);
                    }
                    if (r == 0) break;
                }
            }
    }
    CellKey key(const Eigen::Vector3f& p) const {
        return {static_cast<std::int64_t>(std::floor(p.x() / cell_)), static_cast<std::int64_t>(std::floor(p.y() / cell_)),
                static_cast<std::int64_t>(std::floor(p.z() / cell_))};
    }
    const std::vector<Eigen::Vector3f>& points_;
    double cell_;
    std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> cells_;
};

/// Points on every triangle at most `spacing` apart in rows parallel to its longest edge, the
/// rows at most `spacing` apart: about area / spacing^2 of them, however thin the triangle.
std::vector<Eigen::Vector3f> sample_surface(const WorldMesh& world, double spacing) {
    std::vector<Eigen::Vector3f> out;
    for (const auto& t : world.triangles) {
        Eigen::Vector3f a = world.vertices[t[0]], b = world.vertices[t[1]], c = world.vertices[t[2]];
        if ((c - a).squaredNorm() > (b - a).squaredNorm()) std::swap(b, c);  // a-b: the longest edge
        if ((c - b).squaredNorm() > (b - a).squaredNorm()) std::swap(a, c);
        const Eigen::Vector3f base = b - a;
        const double base_length = base.norm();
        const double height = base_length > 0 ? base.cross(c - a).norm() / base_length : 0.0;
        const int rows = std::max(1, static_cast<int>(std::ceil(height / spacing)));
        for (int j = 0; j <= rows; ++j) {
            const float v = static_cast<float>(j) / rows;
            const Eigen::Vector3f from = a + v * (c - a), to = b + v * (c - b);
            const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / spacing)));
            for (int i = 0; i <= n; ++i) out.push_back(from + (static_cast<float>(i) / n) * (to - from));
        }
    }
    return out;
}

std::vector<Eigen::Vector3f> sphere_directions(int n) {
    std::vector<Eigen::Vector3f> dirs;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
        dirs.emplace_back(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)), static_cast<float>(z));
    }
    return dirs;
}

}  // namespace

ModelEvaluation evaluate_model(const WorldMesh& world, const std::vector<Eigen::Vector3f>& model,
                               const Pose2& start, const EvaluationParams& params,
                               const std::vector<std::size_t>& image_points) {
    ModelEvaluation out;
    std::vector<std::size_t> image_ends;  // one past each image's last point
    for (const std::size_t n : image_points) image_ends.push_back((image_ends.empty() ? 0 : image_ends.back()) + n);
    if (!image_points.empty() && image_ends.back() != model.size()) {
        throw std::invalid_argument("evaluation: the images' point counts do not add up to the model's points");
    }
    const ObstacleMap obstacles(world, params.robot_height_m);
    if (obstacles.clearance_m(start.translation()) < params.footprint_radius_m) {
        throw std::invalid_argument("evaluation: the start is in or too near an obstacle");
    }
    // Probes: a fine lattice through the start flooded over the places the robot fits (fine, so
    // that it passes doors little wider than the robot), every probe_spacing_m of it kept.
    const double step = 0.05;
    const int every = std::max(1, static_cast<int>(std::lround(params.probe_spacing_m / step)));
    std::vector<Eigen::Vector2d> probes;
    std::unordered_set<std::int64_t> seen;
    const auto id = [](int i, int j) { return (static_cast<std::int64_t>(i) << 32) ^ static_cast<std::uint32_t>(j); };
    std::deque<std::pair<int, int>> queue{{0, 0}};
    seen.insert(id(0, 0));
    while (!queue.empty()) {
        const auto [i, j] = queue.front();
        queue.pop_front();
        if (i % every == 0 && j % every == 0) probes.push_back(start.translation() + Eigen::Vector2d(i * step, j * step));
        for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const Eigen::Vector2d q = start.translation() + Eigen::Vector2d((i + di) * step, (j + dj) * step);
            if (seen.count(id(i + di, j + dj)) || !obstacles.inside(q) ||
                obstacles.clearance_m(q) < params.footprint_radius_m) {
                continue;
            }
            seen.insert(id(i + di, j + dj));
            queue.emplace_back(i + di, j + dj);
        }
    }
    out.probes = static_cast<int>(probes.size());
    // The visible surface: ray hits from every probe, one per cube.
    const RayCaster caster(world);
    const std::vector<Eigen::Vector3f> dirs = sphere_directions(params.rays_per_probe);
    const float z = world.floor_z() + static_cast<float>(params.sensor_height_m);
    std::vector<std::vector<Eigen::Vector3f>> hits(probes.size());
    parallel_chunks(probes.size(), 16, 0, [&](int, std::size_t first, std::size_t last) {
        for (std::size_t p = first; p < last; ++p) {
            const Eigen::Vector3f o(static_cast<float>(probes[p].x()), static_cast<float>(probes[p].y()), z);
            for (const Eigen::Vector3f& d : dirs) {
                if (const auto h = caster.cast(o, d, static_cast<float>(params.range_m))) hits[p].push_back(o + h->distance_m * d);
            }
        }
    });
    std::unordered_map<CellKey, Eigen::Vector3f, CellHash> visible;
    const double c = params.sample_spacing_m;
    for (const auto& list : hits) {
        for (const Eigen::Vector3f& h : list) {
            visible.emplace(CellKey{static_cast<std::int64_t>(std::floor(h.x() / c)), static_cast<std::int64_t>(std::floor(h.y() / c)),
                                    static_cast<std::int64_t>(std::floor(h.z() / c))}, h);
        }
    }
    out.visible_samples = visible.size();
    out.model_points = model.size();
    if (!model.empty()) {
        const PointIndex model_index(model, params.completeness_distance_m);
        std::vector<std::size_t> first_covered(image_ends.size(), 0);  // samples first covered by image k
        for (const auto& [key, p] : visible) {
            const std::size_t first = model_index.first_within(p, params.completeness_distance_m);
            if (first == model.size()) continue;
            ++out.covered_samples;
            if (!image_ends.empty()) {
                ++first_covered[std::upper_bound(image_ends.begin(), image_ends.end(), first) - image_ends.begin()];
            }
        }
        std::size_t sum = 0;
        for (const std::size_t n : first_covered) out.covered_by_image.push_back(sum += n);
    }
    out.completeness = out.visible_samples ? static_cast<double>(out.covered_samples) / out.visible_samples : 0.0;
    // Accuracy against dense samples of the whole surface.
    const std::vector<Eigen::Vector3f> surface = sample_surface(world, params.accuracy_sample_m);
    const PointIndex surface_index(surface, 0.1);
    std::vector<double> errors(model.size());
    parallel_chunks(model.size(), 16, 0, [&](int, std::size_t first, std::size_t last) {
        for (std::size_t i = first; i < last; ++i) errors[i] = surface_index.nearest(model[i], params.max_error_m);
    });
    if (!errors.empty()) {
        double sum = 0.0;
        std::size_t beyond = 0;
        for (double e : errors) sum += e, beyond += e > params.outlier_distance_m;
        out.mean_error_m = sum / errors.size();
        out.share_beyond_outlier = static_cast<double>(beyond) / errors.size();
        std::sort(errors.begin(), errors.end());
        out.median_error_m = errors[errors.size() / 2];
        out.p95_error_m = errors[std::min(errors.size() - 1, static_cast<std::size_t>(0.95 * errors.size()))];
    }
    return out;
}

}  // namespace nbv::drivers
