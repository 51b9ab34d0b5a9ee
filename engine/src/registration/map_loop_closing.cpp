#include "nbv/engine/registration/map_loop_closing.hpp"

#include <algorithm>

#include "nbv/engine/registration/loop_closing.hpp"

namespace nbv {

LoopClosure close_loop(ScanMap& map, int first, int last, LoopClosingMethod method,
                       const PoseGraphParams& graph_params) {
    LoopClosure loop;
    loop.first = first, loop.last = last;
    const int n = static_cast<int>(map.size());
    if (first < 0 || last >= n || last - first < 1) {
        loop.failure = "a loop needs two images in order";
        return loop;
    }
    std::vector<Eigen::Isometry3d> poses = map.poses();
    const Eigen::Isometry3d guess = poses[first].inverse() * poses[last];
    loop.registration =
        register_icp(map.scan(first).cloud, map.scan(last).cloud, guess, map.params().icp);
    if (!loop.registration.accepted()) {
        loop.failure = "the closing registration failed: " + loop.registration.failure;
        return loop;
    }
    const Eigen::Isometry3d measured = loop.registration.T_target_source;
    const std::vector<Eigen::Isometry3d> chain(poses.begin() + first, poses.begin() + last + 1);
    loop.error_before = loop_error(chain, measured);

    PoseConstraint c;
    c.a = first, c.b = last, c.T_a_b = measured;
    c.source = PoseConstraint::Source::LoopClosure;
    // The information is of the target (first image's) frame already.
    c.information = loop.registration.information;
    map.add_constraint(c);

    if (method == LoopClosingMethod::Slerp) {
        const std::vector<Eigen::Isometry3d> corrected = distribute_loop_error(chain, measured);
        const Eigen::Isometry3d follow = corrected.back() * poses[last].inverse();
        for (int i = first; i <= last; ++i) poses[i] = corrected[i - first];
        for (int i = last + 1; i < n; ++i) poses[i] = follow * poses[i];
    } else {
        PoseGraphParams p = graph_params;
        p.fixed_image = std::clamp(p.fixed_image, 0, n - 1);
        const PoseGraphResult graph = optimise_pose_graph(poses, map.constraints(), p);
        if (!graph.converged) {
            loop.failure = "the pose graph did not converge: " + graph.message;
            return loop;
        }
        poses = graph.T_map_scan;
    }
    map.set_poses(poses);
    const std::vector<Eigen::Isometry3d> after(poses.begin() + first, poses.begin() + last + 1);
    loop.error_after = loop_error(after, measured);
    loop.closed = true;
    return loop;
}

std::vector<int> loop_candidates(const ScanMap& map, int index, double distance_m, int min_gap) {
    std::vector<std::pair<double, int>> near;
    const Eigen::Vector3d origin = map.scan(index).T_map_scan.translation();
    for (int j = 0; j + min_gap <= index; ++j) {
        const bool linked = std::any_of(map.constraints().begin(), map.constraints().end(),
                                        [&](const PoseConstraint& c) {
                                            return (c.a == j && c.b == index) ||
                                                   (c.a == index && c.b == j);
                                        });
        const double d = (map.scan(j).T_map_scan.translation() - origin).norm();
        if (!linked && d <= distance_m) near.emplace_back(d, j);
    }
    std::sort(near.begin(), near.end());
    std::vector<int> out;
    for (const auto& [d, j] : near) out.push_back(j);
    return out;
}

}  // namespace nbv
