// The map of registered images (ScanMap): adding an image, the images a pose overlaps, the
// model merged from them, records for a checkpoint. Registering one image is in
// scan_map_register.cpp, judging it in scan_map_judge.cpp, the pose graph in scan_map_graph.cpp.
#include "nbv/engine/registration/scan_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace nbv {

Matrix6d isotropic_information(double sigma_m, double sigma_rad) {
    Matrix6d info = Matrix6d::Zero();
    info.diagonal().head<3>().setConstant(1.0 / (sigma_rad * sigma_rad));
    info.diagonal().tail<3>().setConstant(1.0 / (sigma_m * sigma_m));
    return info;
}

Matrix6d information_in_frame(const Matrix6d& information_b, const Eigen::Isometry3d& T_b_a) {
    Matrix6d Ad = Matrix6d::Zero();
    const Eigen::Vector3d t = T_b_a.translation();
    Eigen::Matrix3d t_hat;
    t_hat << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
    Ad.topLeftCorner<3, 3>() = T_b_a.linear();
    Ad.bottomRightCorner<3, 3>() = T_b_a.linear();
    Ad.bottomLeftCorner<3, 3>() = t_hat * T_b_a.linear();
    return Ad.transpose() * information_b * Ad;
}

ScanMap::ScanMap(ScanMapParams params) : params_(std::move(params)) {
    if (!(params_.overlap_distance_m > 0) || params_.max_model_images < 1 ||
        !(params_.model_voxel_m > 0) || !(params_.odometry_sigma_m > 0) ||
        !(params_.odometry_sigma_rad > 0) || !(params_.overlap_tie >= 0)) {
        throw std::invalid_argument(
            "scan map: distances, sigmas and max_model_images must be positive, overlap_tie >= 0");
    }
    if (params_.graph.enabled && (params_.graph.max_pair_edges < 0 || !(params_.graph.registration_sigma_m > 0))) {
        throw std::invalid_argument("scan map: the graph needs max_pair_edges >= 0 and registration_sigma_m > 0");
    }
    if (params_.check_free_space &&
        (!(params_.free_space.max_violation_share >= 0) || params_.free_space.max_violation_share > 1 ||
         !(params_.free_space.margin_m >= 0) || !(params_.free_space.bin_rad > 0))) {
        throw std::invalid_argument("scan map: the free-space check needs a share in [0, 1], a margin >= 0 and bins > 0");
    }
}

std::vector<int> ScanMap::overlapping(const Eigen::Isometry3d& T_map_scan, int exclude) const {
    std::vector<std::pair<double, int>> near;
    for (int i = 0; i < static_cast<int>(scans_.size()); ++i) {
        // An image whose registration failed holds only its guess: no reference for others.
        if (i == exclude || !scans_[i].registered) continue;
        const double d = (scans_[i].T_map_scan.translation() - T_map_scan.translation()).norm();
        if (d <= params_.overlap_distance_m) near.emplace_back(d, i);
    }
    std::sort(near.begin(), near.end());
    if (near.size() > static_cast<std::size_t>(params_.max_model_images)) {
        near.resize(params_.max_model_images);
    }
    std::vector<int> out;
    for (const auto& [d, i] : near) out.push_back(i);
    return out;
}

SurfelCloud ScanMap::merged(const std::vector<int>& images) const {
    SurfelCloud all;
    for (int i : images) all.append(scans_.at(i).cloud, scans_.at(i).T_map_scan);
    return voxel_downsample(all, params_.model_voxel_m);
}

PoseConstraint ScanMap::constraint_to_model(const MappedScan& scan, int index) const {
    // One constraint to the nearest model image: measured by the registration, or by the
    // odometry increment where registration failed.
    const int anchor = scan.model_images.front();
    PoseConstraint c;
    c.a = anchor, c.b = index;
    c.T_a_b = scans_[anchor].T_map_scan.inverse() * scan.T_map_scan;
    if (scan.registered) {
        // The information is of T_map_scan (left perturbation in the map); in the anchor's frame.
        c.information = information_in_frame(scan.registration.information, scans_[anchor].T_map_scan);
    } else {
        c.information = isotropic_information(params_.odometry_sigma_m, params_.odometry_sigma_rad);
        c.source = PoseConstraint::Source::Odometry;
    }
    return c;
}

int ScanMap::add_scan(std::string name, SurfelCloud cloud, const Eigen::Isometry3d& guess,
                      const std::optional<CorrectionLimit>& limit,
                      const std::optional<OdometryMeasurement>& odometry) {
    const int index = static_cast<int>(scans_.size());
    if (params_.graph.enabled && odometry && (odometry->from < 0 || odometry->from >= index)) {
        throw std::invalid_argument("scan map: the odometry's measurement starts at an unknown image");
    }
    MappedScan scan;
    scan.name = std::move(name);
    scan.T_map_scan = scan.T_map_scan_guess = guess;
    scan.limit = limit;
    scan.cloud = std::move(cloud);
    if (params_.check_free_space) scan.ranges = SphericalRangeImage(scan.cloud.points, params_.free_space.bin_rad);
    if (params_.graph.enabled) scan.rms_range_m = rms_range(scan.cloud);
    if (scans_.empty()) {
        scan.registered = true;
    } else {
        register_scan(scan, index, limit);
        constraints_.push_back(constraint_to_model(scan, index));
    }
    scans_.push_back(std::move(scan));
    ++revision_;
    if (params_.graph.enabled && index > 0) {
        if (odometry) {
            PoseConstraint c;
            c.a = odometry->from, c.b = index, c.T_a_b = odometry->T_from_to;
            c.information = odometry->information;
            c.source = PoseConstraint::Source::Odometry;
            graph_edges_.push_back(c);
        }
        add_pair_edges(index);
        optimise();
    }
    return index;
}

std::vector<MappedScanRecord> ScanMap::records() const {
    std::vector<MappedScanRecord> out;
    for (const MappedScan& s : scans_) {
        out.push_back({s.name, s.T_map_scan, s.T_map_scan_guess, s.registered, s.failure, s.limit, s.model_images});
    }
    return out;
}

void ScanMap::restore(const std::vector<MappedScanRecord>& records, std::vector<SurfelCloud> clouds,
                      std::vector<PoseConstraint> constraints, std::vector<PoseConstraint> graph_edges) {
    if (records.size() != clouds.size()) throw std::invalid_argument("scan map: one cloud per image record is needed");
    const int n = static_cast<int>(records.size());
    for (const std::vector<PoseConstraint>* edges : {&constraints, &graph_edges}) {
        for (const PoseConstraint& c : *edges) {
            if (c.a < 0 || c.a >= n || c.b < 0 || c.b >= n) {
                throw std::invalid_argument("scan map: a restored constraint names an image it does not have");
            }
        }
    }
    scans_.clear();
    for (int i = 0; i < n; ++i) {
        const MappedScanRecord& r = records[i];
        MappedScan scan;
        scan.name = r.name;
        scan.T_map_scan = r.T_map_scan;
        scan.T_map_scan_guess = r.T_map_scan_guess;
        scan.registered = r.registered;
        scan.failure = r.failure;
        scan.limit = r.limit;
        scan.model_images = r.model_images;
        scan.cloud = std::move(clouds[i]);
        if (params_.check_free_space) scan.ranges = SphericalRangeImage(scan.cloud.points, params_.free_space.bin_rad);
        if (params_.graph.enabled) scan.rms_range_m = rms_range(scan.cloud);
        scans_.push_back(std::move(scan));
    }
    constraints_ = std::move(constraints);
    graph_edges_ = std::move(graph_edges);
    graph_report_ = {};
    ++revision_;
}

int ScanMap::last_registered_before(int index) const {
    int last = std::min(index, static_cast<int>(scans_.size())) - 1;
    while (last > 0 && !scans_[last].registered) --last;  // the first image is always registered
    return std::max(last, 0);
}

std::vector<Eigen::Isometry3d> ScanMap::poses() const {
    std::vector<Eigen::Isometry3d> out;
    for (const MappedScan& s : scans_) out.push_back(s.T_map_scan);
    return out;
}

void ScanMap::set_poses(const std::vector<Eigen::Isometry3d>& T_map_scan) {
    if (T_map_scan.size() != scans_.size()) {
        throw std::invalid_argument("scan map: set_poses needs one pose per image");
    }
    for (std::size_t i = 0; i < scans_.size(); ++i) scans_[i].T_map_scan = T_map_scan[i];
    ++revision_;
}

void ScanMap::add_constraint(const PoseConstraint& c) {
    const int n = static_cast<int>(scans_.size());
    if (c.a < 0 || c.b < 0 || c.a >= n || c.b >= n || c.a == c.b) {
        throw std::invalid_argument("scan map: constraint between unknown images");
    }
    constraints_.push_back(c);
}

const SurfelCloud& ScanMap::model() const {
    if (model_revision_ != revision_) {
        std::vector<int> registered;
        for (std::size_t i = 0; i < scans_.size(); ++i) {
            if (scans_[i].registered) registered.push_back(static_cast<int>(i));
        }
        model_ = merged(registered);
        model_revision_ = revision_;
    }
    return model_;
}

}  // namespace nbv
