#pragma once
// An exploration mission: the robot (through the engine's sensor interfaces), the map of its
// registered images, the attributed grid kept in step with it, and a planner. Each step the
// planner proposes, someone approves (the mission itself with run(), or an operator), and the
// mission executes: it drives the proposal's path open-loop from the estimated pose, takes the
// images, registers each against the model, closes a ring's loop and updates the grid.
//
// The robot's estimate is the last registered image's pose moved on by odometry since; the truth
// is never seen here.
#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>
#include <string>
#include <vector>

#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/exploration/exploration_planner.hpp"
#include "nbv/engine/exploration/localizer.hpp"
#include "nbv/engine/exploration/mission_checkpoint.hpp"
#include "nbv/engine/exploration/mission_log.hpp"
#include "nbv/engine/planning/map_grid.hpp"
#include "nbv/engine/registration/map_loop_closing.hpp"
#include "nbv/engine/registration/scan_map.hpp"
#include "nbv/engine/robot_description.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv {

struct MissionParams {
    /// Vertices in no triangle get no normal (TriangulationParams::unconnected_normal).
    AcquisitionParams acquisition = [] {
        AcquisitionParams p;
        p.triangulation.unconnected_normal = UnconnectedNormal::Unknown;
        return p;
    }();
    /// Registration keeps the odometry guess along directions the pairs leave unconstrained
    /// (a corridor's axis) instead of failing: the base's odometry is good over one move. And
    /// it rejects results that the model's seen-through space refutes (after a door crossing
    /// the jambs alone hold the image along the wall). It is planar: the base stands on the
    /// flat floor, so the scanner's height, roll and pitch are the mount's. Left free, the height
    /// drifted 7 cm down over Freiburg 52's 20 m corridor, the floor's points fell below the
    /// grid's floor band and the floor seen far through a door stayed full of unexplored holes
    /// (no way through it). Remission gradients count only where they stand above the
    /// sensor's noise (IcpParams::remission_gradient_min_f), so that a corridor of one material
    /// is seen to leave its axis unconstrained (and a look back follows, see below). The finest
    /// level weighs pairs by their inverse variance (IcpParams::finest_weighting): with point
    /// counts a corridor ring image of few surfels registered 1.6 deg off and every later image
    /// followed (the frontier baseline 71.4% complete; 93.9% with it, docs/PERFORMANCE.md).
    /// The poses are the map's pose graph's (MapGraphParams): the odometry's edges between
    /// consecutive images (odometry_since_image()), the registrations, wrong ones outvoted.
    ScanMapParams map = [] {
        ScanMapParams p;
        p.icp.keep_guess_in_degenerate_directions = true;
        p.icp.planar = true;
        p.icp.remission_gradient_min_f = 4.0;
        p.icp.finest_weighting = SurfelWeighting::InverseVariance;
        p.check_free_space = true;
        p.graph.enabled = true;
        return p;
    }();
    /// The grid; its robot_radius_m, platform_height_m and low_obstacle_min_m are the robot's
    /// (footprint_radius_m, height_m, step_height_m), set by the mission.
    GridConfig grid{};
    LoopClosingMethod loop_closing = LoopClosingMethod::Slerp;  ///< the paper's, for rings
    /// Limits: the mission stops when one is reached and says which (Mission::end()). No image
    /// limit by default (0): a building takes the images it takes (at the old default of 60, 8 of
    /// the random-building suite's 30 seed-1 runs stopped there, and issue 22's 645 m2 floor plan
    /// with a third of it seen). The mission time (the base's
    /// clock: driving, turning, imaging) is the safety limit instead, and the proposal limit
    /// stops a planner that proposes without ever moving.
    int max_scans = 0;
    double max_mission_time_s = 4.0 * 3600.0;
    int max_proposals = 1000;
    /// After a refused motion, one image where the robot stopped, to register its pose again.
    bool relocalise_after_refusal = true;
    /// Where the base refused a translation for a collision, the point its footprint would have
    /// touched (in the contact's sensed direction, from the estimate after the relocalising
    /// image) becomes a low obstacle in the grid (GridCell::bumped), so no plan sends it along
    /// the same line again.
    bool mark_refusals = true;
    /// ... where the contact lies within this distance of where the base stopped (a bumper's or
    /// a safety field's reach). A base that refuses without moving may foresee a collision metres
    /// ahead; marked from there, with a map 0.2 m off, it closed the only door out (Freiburg 52).
    double bump_reach_m = 0.3;
    /// After such a contact the robot backs off this far, straight away from it (always free of
    /// that obstacle), before the next plan. Left in contact, every plan's first step that leaned
    /// towards the obstacle by a centimetre was refused again (Freiburg 52: the same step 38
    /// times along a wall, from an estimate that no image could correct). 0: stays in contact.
    double back_off_m = 0.05;
    /// The estimate between registered images and the bounds on each registration
    /// (localizer.hpp).
    LocalizerParams localizer{};
    /// An image that registered with a direction left to the odometry (a plain corridor's axis:
    /// nothing in it holds the image along the corridor) after a drive of at least
    /// look_back_min_drive_m gets one more image from the same place, facing the image it drove
    /// from: that one sees what the model holds the axis by (the corridor behind, its doors and
    /// end). Where it registers in every direction, its correction of the position moves the
    /// first image too (the turn in place between them adds no distance error). Off: none.
    bool look_back_where_unconstrained = true;
    double look_back_min_drive_m = 1.0;
    /// A device request that timed out (DeviceStatus::Timeout: a scanner's answer lost on its
    /// link) is tried again up to this many times. A device lost, or a timeout beyond these,
    /// ends the mission with the session written (MissionEnd::DeviceFault, the device and its
    /// words in end_reason()); `explore --resume` goes on once the device is back.
    int device_retries = 2;
};

/// `config` with its robot fields set from `robot`: the footprint radius, the platform height and
/// the step height (the lowest obstacle). What the mission's grid uses, and whoever rebuilds
/// a session's grid (review, gains) must use the same.
GridConfig grid_config_for(const RobotDescription& robot, GridConfig config = {});

/// How a mission ended; Running while it goes on.
enum class MissionEnd { Running, Finished, ImageLimit, TimeLimit, ProposalLimit, Stopped, DeviceFault };
/// "running", "finished", "image_limit", "time_limit", "proposal_limit", "stopped",
/// "device_fault".
const char* to_string(MissionEnd end);
/// ImageLimit, TimeLimit or ProposalLimit.
inline bool is_limit(MissionEnd end) {
    return end == MissionEnd::ImageLimit || end == MissionEnd::TimeLimit || end == MissionEnd::ProposalLimit;
}

/// One image as taken, for whoever keeps the session (its pose may change later: read it from
/// the map).
struct TakenImage {
    int index = 0;
    std::string name;
    const ProcessedScan* scan = nullptr;
    const RgbImage* picture = nullptr;  ///< the camera's picture that coloured it (empty: none)
};

class Mission {
public:
    Mission(DepthScanner& scanner, Camera& camera, MobileBase& base, RobotDescription robot,
            ExplorationPlanner& planner, MissionParams params = {});

    /// A mission resumed where `checkpoint` left it (after its process died): the map of its
    /// images (clouds[i] the points of checkpoint.images[i] as they were taken) and graph, the
    /// grid, the log and counts, the estimate with its uncertainty, and `planner` (a fresh one
    /// of the kind that ran) given checkpoint.planner. The robot stands where it stood then;
    /// `base`'s odometry starts again there and its clock goes on from checkpoint.mission_time_s.
    /// Logged as an operator event. Throws std::invalid_argument where the checkpoint does not fit.
    Mission(DepthScanner& scanner, Camera& camera, MobileBase& base, RobotDescription robot,
            ExplorationPlanner& planner, MissionParams params, const MissionCheckpoint& checkpoint,
            std::vector<SurfelCloud> clouds);
    /// The mission as it is now (see mission_checkpoint.hpp). Taken between steps (on_step) it
    /// holds the planner as the last report left it; taken in on_image, during a proposal, the
    /// planner's part is as the last report left it too, and a resumed mission proposes again.
    MissionCheckpoint checkpoint() const;

    /// The planner's next proposal (logged).
    Proposal propose();
    /// Executes a proposal (logged with its outcome) and tells the planner.
    Outcome execute(const Proposal& proposal);
    /// A view the operator asks for instead: a path from the robot to (x, y) and one image at
    /// yaw; nullopt with `why` when the cell is not free ground or cannot be reached.
    std::optional<Proposal> override_view(const Pose2& goal, std::string& why) const;
    /// The operator refuses to cross door `door` (the planner's index): logged, never proposed
    /// again. False with `why` for a door the planner does not know.
    bool refuse_door(int door, std::string& why);
    /// Proposes and executes until Finished or a limit; `on_step` sees each outcome.
    void run(const std::function<void(const Proposal&, const Outcome&)>& on_step = {});

    /// The mission has ended (Finished, a limit or a stop): nothing more is executed.
    bool finished() const { return end_ != MissionEnd::Running; }
    MissionEnd end() const { return end_; }
    /// Why the mission ended, in words ("" while it runs).
    const std::string& end_reason() const { return end_reason_; }
    /// Ends the mission (MissionEnd::Stopped) for `reason`, an operator's or the station's.
    void stop(const std::string& reason);
    /// From any thread (the operator's stop, Ctrl-C): the scan or motion under way is cut short
    /// through the devices' interrupt() (an image under way is discarded, never registered; a
    /// motion stops where it is and counts as far as it went), and the mission ends Stopped for
    /// `reason` at once; the proposal under way is abandoned (not reported to the planner, so a
    /// resumed mission proposes it again).
    void interrupt(const std::string& reason);
    /// Ends the mission where a limit is reached (see limit_reached()); true if it did.
    bool stop_at_limit();
    void log_operator(const std::string& text);

    const ScanMap& map() const { return map_; }
    const AttributedGrid& grid() const { return grid_.grid(); }
    const ExplorationPlanner& planner() const { return planner_; }
    int max_scans() const { return params_.max_scans; }  ///< 0: no image limit
    int max_proposals() const { return params_.max_proposals; }
    /// The limit reached now (ImageLimit, TimeLimit or ProposalLimit), or Running for none.
    MissionEnd limit_reached() const;
    const RobotDescription& robot() const { return robot_; }
    Pose2 pose() const;  ///< the robot's estimated pose now
    const std::vector<LogEntry>& log() const { return log_; }
    double path_length_m() const { return path_length_m_; }
    int refused_motions() const { return refused_motions_; }
    int proposals_executed() const { return executed_; }
    double mission_time_s() const { return base_.time_s(); }
    /// Called with every image right after it is registered.
    void on_image(std::function<void(const TakenImage&)> callback) { on_image_ = std::move(callback); }

private:
    LogEntry& log(MissionEvent event, std::string text, const Proposal* proposal = nullptr);
    /// Another image is allowed (the image limit, if any, is not reached).
    bool images_left() const;
    /// Ends the mission as `end` for `reason` (nothing logged).
    void end_with(MissionEnd end, std::string reason);
    /// Each image still unregistered, registered again against the final map within its own
    /// correction bound, then the graph solved and the grid updated (at the mission's end).
    void register_left_images();
    /// Drives along the waypoints; with `precise_last`, the last leg (through a door) starts
    /// from a registered image where the position has grown too uncertain.
    bool drive(const std::vector<Eigen::Vector2d>& waypoints, double final_yaw, Outcome& outcome,
               bool precise_last = false);
    bool turn_to(double yaw, Outcome& outcome);
    /// With may_look_back, an image left unconstrained in a direction is followed by a look back
    /// (look_back_where_unconstrained); limit_override, where given, replaces the correction
    /// bound from the odometry's uncertainty. -1 where the scanner gave no image: the mission
    /// has ended then (end_on_device).
    int take_image(double& unreflected_share, bool may_look_back = true,
                   const CorrectionLimit* limit_override = nullptr);
    /// The look back after image `index` (see look_back_where_unconstrained).
    void look_back(int index);
    /// After image `index` registered, the images since the last registered one that failed
    /// (too little overlap then: a view mostly into the unknown) try again (ScanMap::retry_skipped),
    /// each from its guess moved by the share of the odometry error `index` measured that the
    /// path driven up to it bears.
    void register_skipped_images(int index);
    /// Image `index` and the one before it were both refused by the covariance's bound alone
    /// (MappedScan::refused_by_limit): where the earlier one's registration, taken as its pose,
    /// makes the odometry since (`T_from_to`) a guess from which `index` registers within the
    /// bound of that odometry's uncertainty (`limit`), the two images agree where the estimate
    /// does not, and both are taken. One image that contradicts the estimate is refused; two
    /// that agree with each other outvote it, where the robot drove between them (two images
    /// of one stop share their view's ambiguities). True where they were taken.
    bool register_by_agreement(int index, const Eigen::Isometry3d& T_from_to, const CorrectionLimit& limit);
    /// Counts a straight move of moved_m along `direction` (unit, map frame) from commanded_.
    void record_drive(const Eigen::Vector2d& direction, double moved_m);
    /// A contact the base sensed when it refused a translation.
    struct Contact {
        double ahead_m;      ///< how far ahead of where the base stopped the centre was blocked
        double bearing_rad;  ///< the contact's direction from there, relative to the heading
    };
    void mark_refusal(const Contact& contact);
    /// Turns away from the contact and drives back_off_m; a contact on the way is marked too.
    void back_off(const Contact& contact);
    /// The scanner's image, a timeout tried again (device_retries); nullopt where there is none,
    /// the mission ended.
    std::optional<DepthImage> acquire_image();
    /// The base's answer to `request` (a rotate or translate that has not moved yet), a timeout
    /// tried again; a result that is not Ok has ended the mission.
    MotionResult command_base(const std::function<MotionResult()>& request);
    /// Ends the mission for a device's failure (`what`: "the scanner", "the base"): Stopped where
    /// it was the interrupt, else DeviceFault; logged.
    void end_on_device(const char* what, DeviceStatus status, const std::string& detail);
    bool interrupted() const { return interrupt_requested_.load(); }
    /// The proposal under way when the mission ended (a device, the interrupt): logged as
    /// abandoned, not reported to the planner (a resumed mission proposes it again).
    Outcome abandon(const Proposal& proposal, Outcome& outcome);
    /// What the odometry measured from the last image to the robot's pose now (the map's
    /// graph edge), with the information of since_image_'s covariance.
    std::optional<OdometryMeasurement> odometry_since_image() const;
    void log_graph();  ///< the last graph solution's left-out edges, as "graph" events

    DepthScanner& scanner_;
    Camera& camera_;
    MobileBase& base_;
    RobotDescription robot_;
    ExplorationPlanner& planner_;
    MissionParams params_;
    ScanMap map_;
    MapGrid grid_;
    Localizer localizer_;  ///< the estimate
    Pose2 commanded_{};  ///< where the open-loop commands have put the robot, in the map
    std::optional<Contact> refused_contact_;  ///< of the current proposal's refused translation
    std::set<std::tuple<int, int, int>> logged_rejections_;  ///< graph edges (a, b, source) logged as left out
    std::vector<LogEntry> log_;
    double path_length_m_ = 0.0;
    std::vector<double> image_path_m_;  ///< path_length_m_ when each image was taken
    int refused_motions_ = 0;
    int executed_ = 0;
    MissionEnd end_ = MissionEnd::Running;
    std::string end_reason_;
    std::function<void(const TakenImage&)> on_image_;
    std::atomic<bool> interrupt_requested_{false};
    mutable std::mutex interrupt_mutex_;
    std::string interrupt_reason_;  ///< guarded by interrupt_mutex_
};

}  // namespace nbv
