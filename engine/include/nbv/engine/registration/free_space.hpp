#pragma once
// Free-space consistency of a registration. ICP only sees the pairs it finds: a pose that puts
// part of the new image where no model point is costs it nothing, even where the model's own
// images looked straight through that space. Through a door, for example, the few jambs are all
// that hold the image along the wall, and a pose 0.28 m along it fits the pairs as well as the
// true one (Freiburg 52, measured: rms 7 mm both). The check counts the new image's points that
// lie in front of what a model image measured along the same direction: space that image saw
// through, where no surface can be. Measured there: 0.7% of the points at the true pose, 6.3% at
// the slid one.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "nbv/engine/registration/surfel_cloud.hpp"

namespace nbv {

struct FreeSpaceCheckParams {
    /// Angular bins of the range images (1 deg: about four returns of the 0.5 deg scanner each).
    double bin_rad = 3.14159265358979323846 / 180.0;
    /// A point is in seen-through space when it is this much nearer than the reference's
    /// range in its bin: a margin plus a share of that range (bins mix ranges at edges).
    double margin_m = 0.10;
    double margin_per_m = 0.02;
    /// Points whose surface a reference sees more obliquely than this are not judged by it.
    double max_incidence_rad = 75.0 * 3.14159265358979323846 / 180.0;
    /// A registration with more of its checked points in seen-through space is rejected.
    double max_violation_share = 0.025;
    int point_stride = 7;  ///< every this many source points are checked
};

/// An image's ranges over the sphere of directions in its own frame: in each bin the nearest
/// return (azimuth about z, elevation from the xy-plane). Bins without a return are unknown.
class SphericalRangeImage {
public:
    SphericalRangeImage() = default;
    SphericalRangeImage(const std::vector<Eigen::Vector3f>& points_in_own_frame, double bin_rad);

    bool empty() const { return range_m_.empty(); }
    /// The nearest return along the direction of `p` (own frame); negative where unknown.
    float range_m(const Eigen::Vector3d& p) const;

private:
    int bin_of(const Eigen::Vector3d& p) const;
    double bin_rad_ = 0.0;
    int azimuth_bins_ = 0, elevation_bins_ = 0;
    std::vector<float> range_m_;
};

struct FreeSpaceReference {
    const SphericalRangeImage* image = nullptr;
    Eigen::Isometry3d T_map_reference = Eigen::Isometry3d::Identity();
};

struct FreeSpaceViolation {
    int checked = 0;    ///< source points in a bin some reference has a return in
    int violating = 0;  ///< ... lying in front of it
    double share() const { return checked > 0 ? static_cast<double>(violating) / checked : 0.0; }
};

/// The source's points at T_map_source against the references' seen-through space.
FreeSpaceViolation free_space_violation(const SurfelCloud& source, const Eigen::Isometry3d& T_map_source,
                                        const std::vector<FreeSpaceReference>& references,
                                        const FreeSpaceCheckParams& params = {});

}  // namespace nbv
