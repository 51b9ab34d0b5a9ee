// The ScanMap's pose graph (MapGraphParams): pairwise registration edges, the graph's solution
// and the edges it leaves out.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {

double rms_range(const SurfelCloud& cloud) {
    double sum = 0.0;
    for (const Eigen::Vector3f& p : cloud.points) sum += p.cast<double>().squaredNorm();
    return cloud.points.empty() ? 1.0 : std::sqrt(sum / cloud.points.size());
}

Matrix6d floored_information(const Matrix6d& information, double sigma_m, double radius_m) {
    // Rotations as displacements at radius_m: delta_scaled = S delta, information_scaled = S^-1 I S^-1.
    Eigen::Matrix<double, 6, 1> s;
    s << radius_m, radius_m, radius_m, 1.0, 1.0, 1.0;
    const Matrix6d scaled = s.cwiseInverse().asDiagonal() * (0.5 * (information + information.transpose())) *
                            s.cwiseInverse().asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(scaled);
    Eigen::Matrix<double, 6, 1> l = eig.eigenvalues().cwiseMax(0.0);
    for (int k = 0; k < 6; ++k) l(k) = l(k) / (1.0 + l(k) * sigma_m * sigma_m);
    const Matrix6d floored = eig.eigenvectors() * l.asDiagonal() * eig.eigenvectors().transpose();
    return s.asDiagonal() * floored * s.asDiagonal();
}

void ScanMap::add_pair_edges(int index) {
    const MappedScan& scan = scans_.at(index);
    // Only beside a registration against the model that its checks accepted (the correction
    // limit, the seen-through space): a pairwise registration alone has none of them, and one
    // placing a flagged image 3 deg off had nothing in the graph to refute it (suite world 5).
    if (!scan.registered) return;
    const std::vector<SurfelCloud> source = prepare_source(scan.cloud, params_.icp);
    // The images it overlaps now (its pose may have been corrected since its model was chosen).
    const std::vector<int> near = overlapping(scan.T_map_scan, index);
    const int count = std::min<int>(static_cast<int>(near.size()), params_.graph.max_pair_edges);
    for (int k = 0; k < count; ++k) {
        const MappedScan& other = scans_[near[k]];
        IcpResult r = register_icp(prepare_target(other.cloud, params_.icp), source,
                                   other.T_map_scan.inverse() * scan.T_map_scan, params_.icp);
        if (!r.accepted()) continue;
        PoseConstraint c;
        c.a = near[k], c.b = index, c.T_a_b = r.T_target_source;
        c.information = floored_information(r.information, params_.graph.registration_sigma_m, scan.rms_range_m);
        c.source = PoseConstraint::Source::Registration;
        graph_edges_.push_back(c);
    }
}

std::vector<PoseConstraint> ScanMap::graph_constraints() const {
    std::vector<PoseConstraint> all = graph_edges_;
    // Each image's latest registration against the model (to its nearest model image), no more
    // certain than a pairwise edge; a flagged image without the odometry's edge keeps the front
    // end's stand-in. Rings' loop closures as they are.
    std::vector<bool> has_odometry(scans_.size(), false), seen(scans_.size(), false);
    for (const PoseConstraint& c : graph_edges_) {
        if (c.source == PoseConstraint::Source::Odometry) has_odometry[c.b] = true;
    }
    for (auto c = constraints_.rbegin(); c != constraints_.rend(); ++c) {  // the latest first
        PoseConstraint f = *c;
        if (c->source != PoseConstraint::Source::LoopClosure) {
            if (seen[c->b]) continue;  // superseded by a later registration of the same image
            seen[c->b] = true;
            if (c->source == PoseConstraint::Source::Odometry) {
                if (!has_odometry[c->b]) all.push_back(f);  // a failed registration's stand-in
                continue;
            }
        }
        f.information = floored_information(c->information, params_.graph.registration_sigma_m,
                                            scans_[c->b].rms_range_m);
        all.push_back(f);
    }
    return all;
}

const GraphReport& ScanMap::optimise() {
    graph_report_ = {};
    const std::vector<PoseConstraint> edges = graph_constraints();
    graph_report_.edges = static_cast<int>(edges.size());
    if (edges.empty()) return graph_report_;
    const PoseGraphResult result = optimise_pose_graph(poses(), edges, params_.graph.solver);
    graph_report_.solved = result.converged;
    if (!result.converged) return graph_report_;
    for (std::size_t k = 0; k < edges.size(); ++k) {
        if (result.rejected[k]) graph_report_.rejected.push_back({edges[k], result.chi2[k]});
    }
    for (std::size_t i = 0; i < scans_.size(); ++i) scans_[i].T_map_scan = result.T_map_scan[i];
    ++revision_;
    return graph_report_;
}

}  // namespace nbv
