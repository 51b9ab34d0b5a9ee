// The mission's images: each taken, registered against the model within the odometry's
// correction bound, added to the grid; two refused images that agree taken together; a look
// back where a corridor left a direction to the odometry; earlier unregistered images tried
// again after a correction.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "nbv/engine/exploration/mission.hpp"
#include "fixed_text.hpp"

namespace nbv {
namespace {

std::string image_name(std::size_t index) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "scan%03zu", index);
    return buffer;
}

}  // namespace

std::optional<OdometryMeasurement> Mission::odometry_since_image() const {
    if (map_.size() == 0) return std::nullopt;
    const int from = static_cast<int>(map_.size()) - 1;
    return localizer_.odometry_since_image(from, map_.scan(from).T_map_scan, base_.odometry());
}

int Mission::take_image(double& unreflected_share, bool may_look_back, const CorrectionLimit* limit_override) {
    std::optional<DepthImage> image = acquire_image();
    if (!image) return -1;
    const RgbImage picture = camera_.capture();
    ProcessedScan scan = process_depth_image(std::move(*image), picture, robot_, params_.acquisition);
    unreflected_share = scan.image.size() > 0 ? static_cast<double>(scan.unreflected_beams) / scan.image.size() : 0.0;
    const Eigen::Isometry3d T_map_robot = pose().to_isometry(params_.grid.floor_z_m);
    const Eigen::Isometry3d guess = T_map_robot * robot_.T_robot_scanner;
    CorrectionLimit limit = localizer_.correction_limit(base_.odometry());
    if (limit_override) limit = *limit_override;
    const std::optional<OdometryMeasurement> odometry = odometry_since_image();
    const CorrectionLimit since_image_limit = localizer_.limit_since_image(base_.odometry());
    const int index = map_.add_scan(image_name(map_.size()), surfels_from_mesh(scan.mesh), guess, limit, odometry);
    localizer_.image_taken(base_.odometry());
    image_path_m_.push_back(path_length_m_);
    const MappedScan& s = map_.scan(index);
    // Refused by the covariance's bound right after an image that was too: do the two agree?
    if (!s.registered && !limit_override && odometry && index >= 2) {
        register_by_agreement(index, odometry->T_from_to, since_image_limit);
    }
    // A failed registration keeps the guess; the next image's bound still counts from the last
    // registered one.
    if (s.registered || index == 0) {
        localizer_.anchor(s.T_map_scan, base_.odometry());
    } else {
        localizer_.rebase(s.T_map_scan, base_.odometry());
    }
    std::ostringstream text;
    text << s.name << ": ";
    if (index == 0) {
        text << "defines the map frame";
    } else if (s.registered) {
        const Eigen::Isometry3d correction = guess.inverse() * s.T_map_scan;
        text << "registered against " << s.model_images.size() << " images, rms "
             << fixed(100.0 * s.registration.rms_m, 2) << " cm, odometry corrected by "
             << fixed(100.0 * correction.translation().norm(), 1) << " cm";
        if (s.free_space.checked > 0) text << ", " << fixed(100.0 * s.free_space.share(), 2) << "% in seen-through space";
    } else {
        text << "registration failed (" << s.failure << "); the odometry pose is kept";
    }
    log(MissionEvent::Image, text.str());
    log_graph();
    if (s.registered && index > 0) register_skipped_images(index);
    grid_.update(map_);
    if (on_image_) on_image_({index, s.name, &scan, &picture});
    if (may_look_back) look_back(index);
    return index;
}

void Mission::look_back(int index) {
    const MappedScan& s = map_.scan(index);
    if (!params_.look_back_where_unconstrained || index == 0 || !s.registered ||
        s.registration.degenerate_directions == 0 || !images_left() ||
        image_path_m_[index] - image_path_m_[index - 1] < params_.look_back_min_drive_m) {
        return;
    }
    const std::string name = s.name;  // s may move when the next image is added
    const int left_to_odometry = s.registration.degenerate_directions;
    const Eigen::Vector2d from = robot_pose_from_scan(map_.scan(index - 1).T_map_scan, robot_).translation();
    const Eigen::Vector2d here = pose().translation();
    Outcome turned;
    if (!turn_to(std::atan2(from.y() - here.y(), from.x() - here.x()), turned)) {
        if (!finished()) log(MissionEvent::LookBack, "not taken after " + name + ": " + turned.failure);
        return;
    }
    commanded_ = pose();
    // The first image's bound: its registration measured nothing along the direction it left,
    // so the position is as uncertain as before it (plus the turn's heading).
    std::optional<CorrectionLimit> limit = s.limit;
    if (limit) limit = localizer_.look_back_limit(*limit);
    double unreflected = 0.0;
    const Eigen::Vector3d before = map_.scan(index).T_map_scan.translation();
    const int back = take_image(unreflected, /*may_look_back=*/false, limit ? &*limit : nullptr);
    if (back < 0) return;
    commanded_ = pose();
    const MappedScan& b = map_.scan(back);
    std::ostringstream text;
    text.setf(std::ios::fixed);
    text.precision(1);
    text << b.name << " facing back after " << name << ", which registered with "
         << left_to_odometry << " direction(s) left to the odometry: ";
    if (!b.registered || b.registration.degenerate_directions > 0) {
        text << (b.registered ? "it left one too" : "it did not register") << "; " << name << " kept";
        log(MissionEvent::LookBack, text.str());
        return;
    }
    if (params_.map.graph.enabled) {
        // The graph holds both images (the odometry's edge between them is a turn on the spot):
        // solving it moved the first with the second's registration.
        text << name << " moved by the graph, " << fixed(100.0 * (map_.scan(index).T_map_scan.translation() - before).norm(), 1) << " cm";
        log(MissionEvent::LookBack, text.str());
        return;
    }
    Eigen::Vector3d shift = b.T_map_scan.translation() - b.T_map_scan_guess.translation();
    shift.z() = 0.0;
    std::vector<Eigen::Isometry3d> poses = map_.poses();
    poses[index].translation() += shift;
    map_.set_poses(poses);
    grid_.update(map_);
    text << name << " moved with its correction, " << fixed(100.0 * shift.norm(), 1) << " cm";
    log(MissionEvent::LookBack, text.str());
}

void Mission::log_graph() {
    if (!params_.map.graph.enabled) return;
    const GraphReport& g = map_.last_graph();
    for (const RejectedEdge& r : g.rejected) {
        if (!logged_rejections_.insert({r.edge.a, r.edge.b, static_cast<int>(r.edge.source)}).second) continue;
        std::ostringstream text;
        text << "edge " << map_.scan(r.edge.a).name << " -> " << map_.scan(r.edge.b).name << " ("
             << (r.edge.source == PoseConstraint::Source::LoopClosure ? "loop closure" : "registration")
             << ") left out: chi-square " << r.chi2 << " > " << params_.map.graph.solver.outlier_chi2
             << " at the graph's solution";
        log(MissionEvent::Graph, text.str());
    }
    if (!g.solved && g.edges > 0) log(MissionEvent::Graph, "the pose graph did not converge; poses kept");
}

bool Mission::register_by_agreement(int index, const Eigen::Isometry3d& T_from_to, const CorrectionLimit& limit) {
    const int before = index - 1;
    const MappedScan& a = map_.scan(before);
    const MappedScan& b = map_.scan(index);
    if (a.registered || !a.refused_by_limit || !b.refused_by_limit) return false;
    // Taken at one stop the two see the same view: a structure that repeats misleads both alike
    // (suite w2 s2: a ring's two images agreed 2.8 m off), so they are not two witnesses.
    if (image_path_m_[index] <= image_path_m_[before]) return false;
    // The earlier image where its own registration put it, with every check again (the model's
    // seen-through space among them), then this one from there by the odometry between them.
    MappedScan first = map_.registered_from(before, *a.refused_by_limit, localizer_.hypothesis_limit());
    if (!first.registered) return false;
    MappedScan second = map_.registered_from(index, first.T_map_scan * T_from_to, limit);
    if (!second.registered) return false;
    const Eigen::Isometry3d correction = b.T_map_scan_guess.inverse() * second.T_map_scan;
    map_.accept_registration(before, std::move(first));
    map_.accept_registration(index, std::move(second));
    std::ostringstream text;
    text << map_.scan(before).name << " and " << map_.scan(index).name
         << " agree where the estimate does not: both registered, the estimate corrected by "
         << fixed(100.0 * correction.translation().norm(), 1) << " cm, "
         << fixed(rad_to_deg(Eigen::AngleAxisd(correction.linear()).angle()), 2) << " deg";
    log(MissionEvent::Relocalise, text.str());
    register_skipped_images(before);
    if (params_.map.graph.enabled) map_.optimise();
    return true;
}

void Mission::register_left_images() {
    int registered = 0;
    for (int i = 1; i < static_cast<int>(map_.size()); ++i) {
        if (map_.scan(i).registered) continue;
        const Eigen::Vector3d before = map_.scan(i).T_map_scan.translation();
        const bool ok = map_.retry_registration(i, map_.scan(i).limit);
        std::ostringstream text;
        text << map_.scan(i).name << ": ";
        if (ok) {
            ++registered;
            text << "registered at the mission's end, against the final map, moved "
                 << fixed(100.0 * (map_.scan(i).T_map_scan.translation() - before).norm(), 1) << " cm";
        } else {
            text << "not registered at the mission's end either (" << map_.scan(i).failure << ")";
        }
        log(MissionEvent::Image, text.str());
    }
    if (registered == 0) return;
    if (params_.map.graph.enabled) {
        map_.optimise();
        log_graph();
    }
    grid_.update(map_);
}

void Mission::register_skipped_images(int index) {
    const int last = map_.last_registered_before(index);
    const double span = image_path_m_[index] - image_path_m_[last];
    const auto share = [&](int i) { return span > 1e-6 ? (image_path_m_[i] - image_path_m_[last]) / span : 1.0; };
    for (const ScanMap::SecondTry& t : map_.retry_skipped(index, share)) {
        const MappedScan& s = map_.scan(t.index);
        std::ostringstream text;
        text << s.name << ": ";
        if (t.registered) {
            text << "registered on a second try, after " << map_.scan(index).name << ", moved "
                 << fixed(100.0 * t.moved_m, 1) << " cm";
        } else {
            text << "not registered on a second try (" << s.failure << "); its guess moved "
                 << fixed(100.0 * t.moved_m, 1) << " cm with " << map_.scan(index).name << "'s correction";
        }
        log(MissionEvent::Image, text.str());
    }
}

}  // namespace nbv
