#pragma once
// The registered depth images of a session and the model made of them. A new image is registered
// against the model: the already registered images that overlap its guessed pose, merged in the
// map frame (paper, section II.C: "each new scan is registered into the common coordinate
// system"). A registration that fails keeps the guess (odometry) and flags the image.
//
// Everything derived from the poses (the merged model here, the planner's grid later) is keyed
// by revision(): it changes whenever a pose does, and the model is rebuilt on the next request.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "nbv/engine/registration/free_space.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/pose_graph.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"

namespace nbv {

/// The map's pose graph (pose_graph.hpp): each new image's registration against the model is an
/// edge, and where it was accepted, so are its pairwise registrations against its nearest model
/// images; with the odometry's edges between consecutive images and the rings' loop closures,
/// the graph is solved after every image and the poses are its solution. An edge the others
/// refute is left out (outvoted), also one accepted earlier. A flagged image stays flagged: the
/// odometry places it.
struct MapGraphParams {
    bool enabled = false;  ///< off in a bare ScanMap; missions turn it on (MissionParams::map)
    int max_pair_edges = 4;  ///< pairwise registrations per new image (its nearest model images)
    /// A registration is no more certain than this, in every direction it measured (rotations as
    /// displacements at the image's RMS range): the information of J^T J over thousands of pairs
    /// ignores that neighbouring pairs' errors are not independent (a voxel's discretisation,
    /// the remission's bias). The simulated registrations' errors: 0.2-1 cm.
    double registration_sigma_m = 0.01;
    PoseGraphParams solver = [] {
        PoseGraphParams p;
        p.outlier_chi2 = 16.3;
        return p;
    }();
};

/// A relative pose the base's odometry measured from an earlier image to a new one.
struct OdometryMeasurement {
    int from = 0;                                          ///< the earlier image
    Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();  ///< between the scanner frames
    Matrix6d information = Matrix6d::Identity();           ///< left perturbation in `from`'s frame
};

/// One edge the last graph solution left out.
struct RejectedEdge {
    PoseConstraint edge;
    double chi2 = 0.0;  ///< at that solution (more than MapGraphParams::solver.outlier_chi2)
};

struct GraphReport {
    bool solved = false;
    int edges = 0;
    std::vector<RejectedEdge> rejected;
};

struct ScanMapParams {
    IcpParams icp;
    /// Images whose origins lie within this distance of the new image's guess form its model.
    double overlap_distance_m = 8.0;
    int max_model_images = 6;       ///< the nearest ones, when more overlap
    double model_voxel_m = 0.05;    ///< the merged model's resolution
    /// Information of an odometry constraint, used where registration failed: 1 sigma of
    /// odometry_sigma_m and odometry_sigma_rad.
    double odometry_sigma_m = 0.05;
    double odometry_sigma_rad = 0.02;
    /// With a CorrectionLimit, registration also starts from headings this far apart across the
    /// limit's rotation (0: only from the guess).
    double yaw_hypothesis_step_rad = 0.05;
    double max_yaw_hypothesis_rad = 0.21;  ///< ... up to this far (12 deg) either way
    /// Reject registrations that put the image where the model's images saw through (see
    /// free_space.hpp). With a CorrectionLimit, a rejected registration starts again from
    /// guesses shifted by translation_hypothesis_share of the limit in eight directions.
    bool check_free_space = false;
    FreeSpaceCheckParams free_space{};
    double translation_hypothesis_share = 0.3;
    /// Among the accepted results from several starts, the one with the most support is taken:
    /// the share of the image's surfels whose residual lies within 3 sigma of the data's noise
    /// (the robust sigma of the best-fitting result's residuals). With a CorrectionLimit,
    /// results whose support is within this of the best one's count as equally supported, and
    /// the one that corrects the guess least (translation and rotation, each over the limit's)
    /// is taken; the pyramid without its coarsest level also runs once from the guess. Support
    /// is biased along a corridor: sliding an image back towards the model raises its overlap
    /// (Freiburg 52: 0.58 at 0.52 m along the axis from the true pose, 0.50 at it, rms 0.97
    /// against 1.00 cm). 0: most support, then least rms.
    double overlap_tie = 0.1;
    /// ... among results turned within this of the best one (a heading 8 deg off the odometry's
    /// is found by the overlap; a result near a wrong guess may overlap almost as much).
    double tie_rotation_rad = 0.0175;
    /// With a CorrectionLimit below the coarsest voxel, registration starts one level finer.
    /// Measured in the built-in exploration: nbv poses within 0.6 cm (1.2 cm without), but the
    /// frontier baseline's ring in a doorway slid 0.29 m and three motions were refused; off.
    bool start_at_uncertainty_level = false;
    MapGraphParams graph{};
    /// Fault injection (tests, drills): called with each accepted registration of image `index`
    /// against the model, before it is used; may change it (the pairwise ones are left alone).
    std::function<void(int index, IcpResult& result)> inject_fault;
};

/// How far a registration may move an image from its guess before it is not believed: the
/// guess's own uncertainty (odometry since the last registered image), a few sigma of it.
struct CorrectionLimit {
    double translation_m = 0.0;
    double rotation_rad = 0.0;
    /// How far the registration may tilt the image's vertical away from the guess's (a base on
    /// a flat floor knows its roll and pitch better than any of its other coordinates).
    double tilt_rad = std::numeric_limits<double>::infinity();
    /// The guess's covariance of the scanner's planar pose (x [m], y [m], yaw [rad], map frame)
    /// and the most sigmas (Mahalanobis distance) a correction may measure in it; 0: unchecked.
    /// Unlike the bounds above it knows the directions: after a straight drive the odometry
    /// knows the distance driven (2%) far better than the side-slip its heading drift causes.
    Eigen::Matrix3d planar_covariance = Eigen::Matrix3d::Zero();
    double max_planar_sigmas = 0.0;
};

/// The Mahalanobis distance of the planar correction from `guess` to `registered` (translation
/// along the map's X and Y, yaw about its Z) in `covariance`. Throws std::invalid_argument where
/// the covariance is not positive definite (a zero one with max_planar_sigmas set, say).
double planar_correction_sigmas(const Eigen::Isometry3d& guess, const Eigen::Isometry3d& registered,
                                const Eigen::Matrix3d& covariance);

struct MappedScan {
    std::string name;
    SurfelCloud cloud;                 ///< the image's frame
    Eigen::Isometry3d T_map_scan;      ///< current (registered, maybe loop-corrected) pose
    Eigen::Isometry3d T_map_scan_guess;///< the pose it was added with
    bool registered = false;           ///< false: the guess is kept (see registration.rejection)
    std::string failure;               ///< the rejection for people, with its figures
    IcpResult registration;            ///< against its model (empty for the first image)
    std::vector<int> model_images;     ///< the images it was registered against
    /// Of the accepted registration against the model images' seen-through space (with
    /// ScanMapParams::check_free_space).
    FreeSpaceViolation free_space;
    std::optional<CorrectionLimit> limit;  ///< the bound it was added with
    /// Where a flagged image's registration converged when the covariance's bound alone refused
    /// it (Rejection::CorrectionImprobable: within the norm bounds, every check of its own
    /// passed): a hypothesis that a later image may confirm (registered_from). Empty where it
    /// registered or failed otherwise.
    std::optional<Eigen::Isometry3d> refused_by_limit;
    double rms_range_m = 1.0;          ///< RMS distance of its points from the scanner (the graph's floor)
    SphericalRangeImage ranges;        ///< its own ranges, a reference for later images
};

/// An image of the map as a checkpoint keeps it, without its points (those are the session's
/// file): ScanMap::restore puts it back as it was, without registering it again.
struct MappedScanRecord {
    std::string name;
    Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d T_map_scan_guess = Eigen::Isometry3d::Identity();
    bool registered = false;
    std::string failure;
    std::optional<CorrectionLimit> limit;
    std::vector<int> model_images;
};

class ScanMap {
public:
    explicit ScanMap(ScanMapParams params = {});

    /// Registers `cloud` against the model, starting from T_map_scan_guess, and adds it. The
    /// first image defines the map frame at its guess. Returns the new image's index.
    /// With a `limit`, a registration that moves the image farther from its guess fails (the
    /// model then probably holds too little of the image to match it right).
    /// With MapGraphParams::enabled, the odometry's measurement from an earlier image becomes an
    /// edge and the graph is solved (last_graph()).
    int add_scan(std::string name, SurfelCloud cloud, const Eigen::Isometry3d& T_map_scan_guess,
                 const std::optional<CorrectionLimit>& limit = std::nullopt,
                 const std::optional<OdometryMeasurement>& odometry = std::nullopt);

    /// Solves the pose graph over every edge and takes its poses (bumps revision()).
    const GraphReport& optimise();
    const GraphReport& last_graph() const { return graph_report_; }
    const std::vector<PoseConstraint>& graph_edges() const { return graph_edges_; }

    /// Registers a flagged image (or with `refine` any image) again against the model as it is
    /// now (more images may overlap it), from its current pose; on success its pose and flag
    /// change and a constraint is added. A registered image that fails to refine keeps its pose;
    /// a flagged one that fails again keeps its pose and takes the new failure.
    bool retry_registration(int index, const std::optional<CorrectionLimit>& limit = std::nullopt,
                            bool refine = false);

    /// Image `index` registered again from `start` against the model as it is now, judged by
    /// `limit` about `start`: the image as it would be (`registered` false, with the failure,
    /// where that fails). Changes nothing; accept_registration() takes a registered result,
    /// retry_registration() is this from the image's own pose, taken where it registers.
    MappedScan registered_from(int index, const Eigen::Isometry3d& start,
                               const std::optional<CorrectionLimit>& limit) const;
    /// Takes a registration from registered_from() for image `index`: its pose, flag and a
    /// constraint to its model (bumps revision()).
    void accept_registration(int index, MappedScan registered);

    /// The last registered image before `index` (0, the map frame's, when none later is).
    int last_registered_before(int index) const;

    /// One flagged image's second try (retry_skipped).
    struct SecondTry {
        int index = 0;
        bool registered = false;
        double moved_m = 0.0;  ///< from its pose before, whether it registered or not
    };
    /// After image `index` registered, the flagged images since the last registered one before
    /// it try again, against the model that now holds `index`, within the bounds they were added
    /// with: each from its guess moved by the share share(i) in [0, 1] of the error that
    /// `index`'s registration found in its guess (a mission: of the path driven since the last
    /// registered image), turned about that guess's position. Images that fail again keep the
    /// moved guess, a better estimate than the odometry's alone.
    std::vector<SecondTry> retry_skipped(int index, const std::function<double(int)>& share);

    /// The images as records, and the map restored from them: clouds[i] the points of
    /// records[i] as they were added; the ring constraints and the graph's edges as they were.
    /// Throws std::invalid_argument where the counts or an edge's images do not fit.
    std::vector<MappedScanRecord> records() const;
    void restore(const std::vector<MappedScanRecord>& records, std::vector<SurfelCloud> clouds,
                 std::vector<PoseConstraint> constraints, std::vector<PoseConstraint> graph_edges);

    std::size_t size() const { return scans_.size(); }
    const MappedScan& scan(int index) const { return scans_.at(index); }
    std::vector<Eigen::Isometry3d> poses() const;
    /// Replaces all poses (after loop closing); bumps revision().
    void set_poses(const std::vector<Eigen::Isometry3d>& T_map_scan);
    void add_constraint(const PoseConstraint& constraint);
    const std::vector<PoseConstraint>& constraints() const { return constraints_; }
    std::uint64_t revision() const { return revision_; }
    const ScanMapParams& params() const { return params_; }

    /// The registered images within overlap_distance_m of `T_map_scan` (nearest first, at most
    /// max_model_images), leaving out `exclude`. Images whose registration failed are no
    /// reference: their pose is only a guess.
    std::vector<int> overlapping(const Eigen::Isometry3d& T_map_scan, int exclude = -1) const;
    /// The given images merged in the map frame at model_voxel_m.
    SurfelCloud merged(const std::vector<int>& images) const;
    /// The registered images merged at the current poses (an image whose registration failed
    /// holds only its guess); rebuilt when revision() changed since last time.
    const SurfelCloud& model() const;

private:
    void register_scan(MappedScan& scan, int index, const std::optional<CorrectionLimit>& limit) const;
    /// Refuses (rejection and failure set) a registration of `cloud` from `guess` (map
    /// frame) that the limit or the references' seen-through space refutes (with
    /// check_free_space); `free_space` receives the check's count.
    void judge(IcpResult& result, FreeSpaceViolation& free_space, const SurfelCloud& cloud,
               const Eigen::Isometry3d& guess, const std::optional<CorrectionLimit>& limit,
               const std::vector<FreeSpaceReference>& references) const;

    PoseConstraint constraint_to_model(const MappedScan& scan, int index) const;
    void add_pair_edges(int index);
    std::vector<PoseConstraint> graph_constraints() const;

    ScanMapParams params_;
    std::vector<MappedScan> scans_;
    std::vector<PoseConstraint> constraints_;
    std::vector<PoseConstraint> graph_edges_;  ///< odometry and pairwise registrations
    GraphReport graph_report_;
    std::uint64_t revision_ = 0;
    mutable std::uint64_t model_revision_ = ~std::uint64_t{0};
    mutable SurfelCloud model_;
};

/// The information of a left perturbation in frame b, moved to frame a (delta_b = Ad(T_b_a)
/// delta_a): Ad^T information_b Ad.
Matrix6d information_in_frame(const Matrix6d& information_b, const Eigen::Isometry3d& T_b_a);

/// `information` (rotation, translation) no more certain than sigma_m in any direction, with
/// rotations counted as displacements at radius_m: each eigenvalue l of the scaled information
/// becomes l / (1 + l sigma_m^2). Directions without information keep none.
Matrix6d floored_information(const Matrix6d& information, double sigma_m, double radius_m);

/// The RMS distance of the cloud's points from its origin (1 for an empty cloud).
double rms_range(const SurfelCloud& cloud);

/// Information of an isotropic (sigma_m, sigma_rad) measurement, in (rotation, translation) order.
Matrix6d isotropic_information(double sigma_m, double sigma_rad);

}  // namespace nbv
