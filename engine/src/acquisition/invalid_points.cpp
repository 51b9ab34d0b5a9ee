#include "nbv/engine/acquisition/invalid_points.hpp"

#include <algorithm>
#include <cmath>

namespace nbv {
namespace {

bool out_of_range(const DepthImage& image, int i) {
    const float d = image.range_m[i];
    return !std::isfinite(d) || d < image.min_range_m || d > image.max_range_m;
}

// True when the segment from p to its neighbour q is long and runs along p's beam.
bool along_beam(const Eigen::Vector3f& p, const Eigen::Vector3f& beam,
                const Eigen::Vector3f& q, const InvalidPointParams& params) {
    const Eigen::Vector3f v = q - p;
    const float length = v.norm();
    if (length < params.mixed_min_gap_m) return false;
    const float sin_angle = v.cross(beam).norm() / length;
    return sin_angle < std::sin(params.mixed_max_angle_rad);
}

// Along one image axis: neighbours a, b of the point and their outer neighbours a2, b2 (-1 where
// the image ends or the cell is not in range).
// Along one image axis: neighbours a, b of the point and their outer neighbours a2, b2 (-1 where
// the image ends or the cell is not in range).
bool mixed_along_axis(const std::vector<Eigen::Vector3f>& points, int p_index, int a, int b,
                      int a2, int b2, const InvalidPointParams& params) {
    if (a < 0 || b < 0) return false;
    const Eigen::Vector3f& p = points[p_index];
    const Eigen::Vector3f beam = p.normalized();
    // Rule 1: the point hangs in a gap, both segments run along its beam.
    if (along_beam(p, beam, points[a], params) && along_beam(p, beam, points[b], params)) {
        const float outer_a = a2 < 0 ? 0.0f : (points[a] - points[a2]).norm();
        const float outer_b = b2 < 0 ? 0.0f : (points[b] - points[b2]).norm();
        const float gap = std::min((points[a] - p).norm(), (points[b] - p).norm());
        if (gap > params.mixed_gap_ratio * std::max(outer_a, outer_b)) return true;
    }
    // Rule 2: across a depth jump, the range fits neither side's linear continuation.
    if (a2 < 0 || b2 < 0) return false;
    const float da2 = points[a2].norm(), da = points[a].norm(), dp = p.norm();
    const float db = points[b].norm(), db2 = points[b2].norm();
    const float min_gap = static_cast<float>(params.mixed_min_gap_m);
    if (std::abs(da - db) < 2.0f * min_gap) return false;
    const float off_a = std::abs(dp - (2.0f * da - da2));
    const float off_b = std::abs(dp - (2.0f * db - db2));
    const float tolerance = static_cast<float>(params.mixed_fit_tolerance_m);
    return off_a > std::max(tolerance, 0.5f * std::abs(da - da2)) &&
           off_b > std::max(tolerance, 0.5f * std::abs(db - db2));
}

bool is_mixed(const DepthImage& image, const std::vector<Eigen::Vector3f>& points,
              const std::vector<bool>& in_range, int row, int col,
              const InvalidPointParams& params) {
    auto cell = [&](int r, int c) {
        if (r < 0 || r >= image.rows || c < 0 || c >= image.cols) return -1;
        const int i = image.index(r, c);
        return in_range[i] ? i : -1;
    };
    const int i = image.index(row, col);
    return mixed_along_axis(points, i, cell(row, col - 1), cell(row, col + 1), cell(row, col - 2),
                            cell(row, col + 2), params) ||
           mixed_along_axis(points, i, cell(row - 1, col), cell(row + 1, col), cell(row - 2, col),
                            cell(row + 2, col), params);
}

}  // namespace

InvalidPointCounts mark_invalid_points(DepthImage& image, const RobotDescription& robot,
                                       const InvalidPointParams& params) {
    InvalidPointCounts counts;
    const int n = image.size();
    std::vector<bool> in_range(n, false);
    std::vector<Eigen::Vector3f> points(n, Eigen::Vector3f::Zero());
    const Eigen::Isometry3d& T_robot_scanner = robot.T_robot_scanner;
    auto on_body = [&](const Eigen::Vector3f& p) {
        const Eigen::Vector3d p_robot = T_robot_scanner * p.cast<double>();
        for (const AxisBox& box : robot.body_robot) {
            if (box.contains(p_robot, params.body_margin_m)) return true;
        }
        return false;
    };
    // The body first: the scanner sees parts of the robot closer than its minimum range.
    for (int i = 0; i < n; ++i) {
        if (image.status[i] != PointStatus::Valid) continue;
        if (std::isfinite(image.range_m[i]) && on_body(image.point(i))) {
            image.status[i] = PointStatus::RobotBody;
            ++counts.robot_body;
        } else if (out_of_range(image, i)) {
            image.status[i] = PointStatus::OutOfRange;
            ++counts.out_of_range;
        } else {
            in_range[i] = true;
            points[i] = image.point(i);
        }
    }
    // Decide every mixed point on the unmodified neighbourhood, then mark them.
    std::vector<int> mixed;
    for (int r = 0; r < image.rows; ++r) {
        for (int c = 0; c < image.cols; ++c) {
            const int i = image.index(r, c);
            if (in_range[i] && is_mixed(image, points, in_range, r, c, params)) mixed.push_back(i);
        }
    }
    // At the body's silhouette the spot straddles the robot and what lies behind it: the mixed
    // point's body neighbour was removed above, so the test above cannot see the jump. A point
    // next to a body point and farther than it by a gap may be such a mix: it is dropped with the
    // body (background the other images see anyway).
    std::vector<int> body_edge;
    for (int r = 0; r < image.rows; ++r) {
        for (int c = 0; c < image.cols; ++c) {
            const int i = image.index(r, c);
            if (!in_range[i]) continue;
            bool next_to_body = false;
            for (int dr = -1; dr <= 1 && !next_to_body; ++dr) {
                for (int dc = -1; dc <= 1 && !next_to_body; ++dc) {
                    const int rr = r + dr, cc = c + dc;
                    if (rr < 0 || rr >= image.rows || cc < 0 || cc >= image.cols) continue;
                    const int j = image.index(rr, cc);
                    next_to_body = image.status[j] == PointStatus::RobotBody &&
                                   image.range_m[i] > image.range_m[j] + params.mixed_min_gap_m;
                }
            }
            if (next_to_body) body_edge.push_back(i);
        }
    }
    for (int i : mixed) image.status[i] = PointStatus::MixedReturn;
    counts.mixed_return = static_cast<int>(mixed.size());
    for (int i : body_edge) {
        if (image.status[i] == PointStatus::MixedReturn) continue;
        image.status[i] = PointStatus::RobotBody;
        ++counts.robot_body;
    }
    return counts;
}

}  // namespace nbv
