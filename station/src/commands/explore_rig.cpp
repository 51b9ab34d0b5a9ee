#include "commands/explore_rig.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "checkpoint_json.hpp"
#include "cli_support.hpp"
#include "exploration_summary.hpp"
#include "commands/explore_resume.hpp"
#include "commands/rosi_commands.hpp"
#include "nbv/drivers/base/line_base.hpp"
#include "nbv/drivers/io/base_device_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/lms/rosi_scanner.hpp"
#include "nbv/engine/math/angles.hpp"
#ifdef NBV_HAVE_ROS
#include "commands/ros_mission_views.hpp"
#include "nbv/drivers/ros/ros_base.hpp"
#include "nbv/drivers/ros/mission_publisher.hpp"
#include "nbv/drivers/ros/session_bag.hpp"
#include "nbv/drivers/ros/operator_topics.hpp"
#include "nbv/drivers/ros/ros_camera.hpp"
#include "nbv/drivers/ros/ros_scanner.hpp"
#include "nbv/drivers/ros/urdf_robot.hpp"
#include "nbv/drivers/ros/ros_cloud_scanner.hpp"
#endif

namespace nbv::station {
namespace {

class SimulatedRig final : public ExploreRig {
public:
    SimulatedRig(const drivers::WorldMesh& world, const Pose2& start, const RobotDescription& robot,
                 const drivers::SimulationConfig& config)
        : sim_(world, start, robot, config) {}
    DepthScanner& scanner() override { return sim_.scanner(); }
    nbv::Camera& camera() override { return sim_.camera(); }
    MobileBase& base() override { return sim_.base(); }
    std::optional<Pose2> true_pose() const override { return sim_.true_pose(); }
    nlohmann::json checkpoint_state() const override { return {{"simulator", simulator_json(sim_)}}; }

private:
    drivers::SimulatedRobot sim_;
};

/// Polls `read` (a base's odometry report, or none yet) until it gives one, for up to `wait_s`.
template <typename Read>
auto first_report(Read read, double wait_s) {
    auto report = read();
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
         !report && std::chrono::steady_clock::now() < until; report = read()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return report;
}

/// The motion the robot's odometry counted from the report `then` to `now`, in the robot's frame
/// (a resumed mission's estimate moves on by it).
Pose2 motion_since_checkpoint(const Pose2& then, const Pose2& now) {
    const Pose2 moved = then.inverse() * now;
    spdlog::info("the robot's odometry counted {:.3f} m and {:.1f} deg after the checkpoint", moved.translation().norm(),
                 rad_to_deg(moved.yaw_rad));
    return moved;
}

constexpr const char* kNoReport = "the robot reports no odometry yet: the motion since the checkpoint is not known";

/// A robot without a camera device: no image, so the scans stay uncoloured (as a camera that
/// gave none leaves them).
class NoCamera final : public nbv::Camera {
public:
    explicit NoCamera(PinholeCamera intrinsics) : intrinsics_(intrinsics) {}
    const PinholeCamera& intrinsics() const override { return intrinsics_; }
    RgbImage capture() override { return {}; }

private:
    PinholeCamera intrinsics_;
};

class DeviceRig final : public ExploreRig {
public:
    DeviceRig(std::unique_ptr<DepthScanner> scanner, std::unique_ptr<nbv::Camera> camera, std::unique_ptr<drivers::LineBase> base)
        : scanner_(std::move(scanner)), camera_(std::move(camera)), base_(std::move(base)) {}
    DepthScanner& scanner() override { return *scanner_; }
    nbv::Camera& camera() override { return *camera_; }
    MobileBase& base() override { return *base_; }
    std::optional<Pose2> true_pose() const override { return std::nullopt; }
    nlohmann::json checkpoint_state() const override {
        nlohmann::json devices = nlohmann::json::object();
        if (const std::optional<drivers::BaseReading> r = base_->reading()) devices["base"] = {{"pose", pose2_json(r->pose)}, {"clock_s", r->clock_s}};
        return {{"devices", devices}};
    }
    Pose2 moved_since_checkpoint() const override { return moved_; }

    /// The motion the base counted since its report `then`, from its first report (waited for up
    /// to `wait_s`).
    void measure_motion_since(const drivers::BaseReading& then, double wait_s) {
        const std::optional<drivers::BaseReading> now = first_report([this] { return base_->reading(); }, wait_s);
        if (!now) return spdlog::warn(kNoReport);
        if (now->clock_s < then.clock_s) {
            return spdlog::warn("the base's clock went back since the checkpoint (it restarted): the robot is taken to "
                                "stand where the checkpoint's estimate put it");
        }
        moved_ = motion_since_checkpoint(then.pose, now->pose);
    }

private:
    std::unique_ptr<DepthScanner> scanner_;
    std::unique_ptr<nbv::Camera> camera_;
    std::unique_ptr<drivers::LineBase> base_;
    Pose2 moved_{};
};

#ifdef NBV_HAVE_ROS
class RosRig final : public ExploreRig {
public:
    RosRig(std::shared_ptr<drivers::RosNode> node, const Pose2& start, RobotDescription& robot, const RosRigOptions& options)
        : node_(std::move(node)),
          camera_(camera_of(node_, robot, options.ros.camera_raw_topic)),
          base_(node_, [&] {
              drivers::RosBaseConfig c;
              c.start = start, c.max_speed_mps = robot.max_speed_mps, c.max_turn_rate_rad_s = robot.max_turn_rate_rad_s;
              c.control = options.ros.goals ? drivers::RosBaseControl::Goals : drivers::RosBaseControl::Velocity;
              return c;
          }()) {
        if (!options.ros.cloud_topic.empty()) {
            drivers::RosCloudScannerConfig c;
            c.cloud_topic = options.ros.cloud_topic;
            sweeps_ = std::make_unique<drivers::RosCloudScanner>(node_, c, robot.T_robot_scanner);
        } else {
            drivers::RosScannerConfig c;
            if (options.ros.angles_from_tf) c.angle_source = drivers::RosiAngleSource::Tf;
            lines_ = std::make_unique<drivers::RosScanner>(node_, c);
            if (options.ros.angles_from_tf) mounts_from_tf(robot);
        }
        if (options.body_from_description) body_from_description(robot);
    }
    DepthScanner& scanner() override { return sweeps_ ? static_cast<DepthScanner&>(*sweeps_) : *lines_; }
    nbv::Camera& camera() override { return *camera_; }
    MobileBase& base() override { return base_; }
    std::optional<Pose2> true_pose() const override { return std::nullopt; }
    nlohmann::json checkpoint_state() const override {
        nlohmann::json ros = nlohmann::json::object();
        if (const std::optional<Pose2> p = base_.reported()) ros["odom"] = pose2_json(*p);
        return {{"ros", ros}};
    }
    Pose2 moved_since_checkpoint() const override { return moved_; }
    void show(const Mission& mission) override;
    void image_taken(const TakenImage& image) override {
        // The camera's picture that coloured it, where the camera is the robot's.
        const auto* camera = dynamic_cast<const drivers::RosCamera*>(camera_.get());
        if (!recorder_) return;
        const double picture_s = camera ? camera->last_stamp_s() : 0.0;
        // A sweep's image is marked by the sweep's stamp.
        recorder_->image(image.name, lines_ ? lines_->last_window() : drivers::RosImageWindow{sweeps_->last_stamp_s(), sweeps_->last_stamp_s()},
                         picture_s);
    }
    /// Records the session into `bag` from now on, with the topics `ros` reads the robot on.
    void record(const std::string& bag, const RosRobotOptions& ros) {
        try {
            drivers::BagTopics topics;
            topics.cloud = ros.cloud_topic;
            if (!ros.camera_raw_topic.empty()) topics.camera = ros.camera_raw_topic, topics.camera_raw = true;
            recorder_ = std::make_unique<drivers::SessionBagRecorder>(node_, bag, topics);
            // The first image from lines begins only once the bag receives what the mission
            // assembles and colours it from (an image of sweeps is one message, recorded whole or
            // not at all; waiting for one there changed which sweeps the mission took).
            std::vector<std::string> inputs;
            if (ros.cloud_topic.empty()) {
                inputs = {topics.scan, ros.angles_from_tf ? std::string("/tf") : topics.joint};
                if (dynamic_cast<const drivers::RosCamera*>(camera_.get())) inputs.push_back(topics.camera);
            }
            for (const std::string& silent : recorder_->wait_for(inputs, 5.0)) {
                spdlog::warn("ROS: --record: nothing on {} within 5 s: the bag may lack the first image's beginning", silent);
            }
        } catch (const drivers::BagError& e) {
            throw InputError(std::string("--record: ") + e.what());
        }
        spdlog::info("ROS: recording the session into {}", bag);
    }
    std::shared_ptr<void> take_commands(StationBackend& backend) override {
        const auto answer = [](const ActionResult& r) { return drivers::OperatorAnswer{r.status, r.message}; };
        drivers::OperatorCommands c;
        c.approve = [&backend, answer] { return answer(backend.approve()); };
        c.pause = [&backend, answer] { return answer(backend.pause()); };
        c.resume = [&backend, answer] { return answer(backend.resume()); };
        c.stop = [&backend, answer] { return answer(backend.stop()); };
        c.override_view = [&backend, answer](const Pose2& goal) { return answer(backend.override_view(goal)); };
        c.decide_door = [&backend, answer](int door, bool approve) { return answer(backend.decide_door(door, approve)); };
        spdlog::info("ROS: the operator's commands also from operator/approve, override, door_approve, door_refuse, "
                     "pause, resume and stop");
        return std::make_shared<drivers::OperatorTopics>(node_, std::move(c));
    }

    /// The motion the robot's odometry counted since it reported `then` (waited for up to `wait_s`).
    void measure_motion_since(const Pose2& then, double wait_s) {
        const std::optional<Pose2> now = first_report([this] { return base_.reported(); }, wait_s);
        if (!now) return spdlog::warn(kNoReport);
        moved_ = motion_since_checkpoint(then, *now);
    }

private:
    /// The scanner's and the camera's mounts as tf gives them (the robot's URDF), instead of the
    /// robot file's.
    void mounts_from_tf(RobotDescription& robot) {
        robot.T_robot_scanner = lines_->mount_from_tf(5.0);
        const Eigen::Vector3d at = robot.T_robot_scanner.translation();
        spdlog::info("ROS: the scanner's mount from tf: at ({:.3f}, {:.3f}, {:.3f}) m in base_link, {}", at.x(), at.y(), at.z(),
                     lines_->tilting() ? "a tilting unit (its plane turned about another axis than the middle beam)"
                                       : "a RoSi (its plane turned about the middle beam)");
        const auto* camera = dynamic_cast<const drivers::RosCamera*>(camera_.get());
        if (!camera) return;
        const std::string frame = camera->frame();
        if (const std::optional<Eigen::Isometry3d> T = frame.empty() ? std::nullopt : lines_->in_scanner_frame(frame, 2.0)) {
            robot.T_scanner_camera = *T;
            spdlog::info("ROS: the camera's mount from tf ({})", frame);
        } else {
            spdlog::warn("ROS: no tf to the camera's frame '{}': the robot file's camera mount", frame);
        }
    }
    /// The robot's body, footprint and height from its URDF on the master (robot_description),
    /// where it has one; the scanner's mount is known by now.
    void body_from_description(RobotDescription& robot) {
        const std::optional<std::string> urdf = node_->string_param("robot_description");
        if (!urdf) return spdlog::info("ROS: no robot_description on the master: the default robot's body and footprint");
        try {
            const drivers::UrdfBody body = drivers::read_urdf_body(*urdf, drivers::RosScannerConfig{}.base_frame);
            drivers::apply_urdf_body(body, robot);
            for (const std::string& link : body.mesh_links) {
                spdlog::warn("ROS: robot_description: link '{}' has mesh collisions, not counted in the body", link);
            }
        } catch (const std::invalid_argument& e) {
            throw InputError(std::string("robot_description: ") + e.what());
        }
        spdlog::info("ROS: the robot '{}' from robot_description: footprint radius {:.3f} m ({} corners), height {:.2f} m, {} body boxes",
                     robot.name, robot.footprint_radius_m, robot.footprint_polygon_m.size(), robot.height_m, robot.body_robot.size());
    }
    /// The robot's camera where its CameraInfo comes (`robot` takes its intrinsics), else none.
    static std::unique_ptr<nbv::Camera> camera_of(const std::shared_ptr<drivers::RosNode>& node, RobotDescription& robot,
                                                  const std::string& raw_topic) {
        drivers::RosCameraConfig config;
        if (!raw_topic.empty()) config.image_topic = raw_topic, config.raw = true;
        auto camera = std::make_unique<drivers::RosCamera>(node, config);
        if (const std::optional<PinholeCamera> pinhole = camera->wait_for_info(3.0)) {
            robot.camera = *pinhole;
            return camera;
        }
        spdlog::warn("ROS: no CameraInfo on camera/camera_info within 3 s: the images stay uncoloured");
        return std::make_unique<NoCamera>(robot.camera);
    }
    std::shared_ptr<drivers::RosNode> node_;
    std::unique_ptr<nbv::Camera> camera_;
    drivers::RosBase base_;
    std::unique_ptr<drivers::RosScanner> lines_;       ///< the RoSi's LaserScan lines, or ...
    std::unique_ptr<drivers::RosCloudScanner> sweeps_;  ///< ... an assembler's sweeps
    Pose2 moved_{};
    drivers::MissionPublisher publisher_{node_};
    std::size_t events_shown_ = 0;
    std::unique_ptr<drivers::SessionBagRecorder> recorder_;  ///< last member: it stops writing first
};

void RosRig::show(const Mission& mission) {
    const SurfelCloud& model = mission.map().model();
    publisher_.model(model.points, model.color);
    publish_grid(publisher_, mission.grid());
    publisher_.markers(mission_markers(mission));
    const std::vector<LogEntry>& log = mission.log();
    for (; events_shown_ < log.size(); ++events_shown_) publisher_.event(to_json(log[events_shown_]).dump());
    if (const std::optional<Pose2> odom = base_.reported()) publisher_.map_to_odom(mission.pose(), *odom);
}
#endif

template <typename Open>
auto opened(const std::string& what, Open&& open) {
    try {
        return open();
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    } catch (const std::exception& e) {  // SerialError, std::runtime_error, std::invalid_argument
        throw InputError(what + ": " + e.what());
    }
}

}  // namespace

std::unique_ptr<ExploreRig> simulated_rig(const drivers::WorldMesh& world, const Pose2& start, const RobotDescription& robot,
                                          const drivers::SimulationConfig& config) {
    return std::make_unique<SimulatedRig>(world, start, robot, config);
}

std::unique_ptr<ExploreRig> device_rig(const std::string& robot_file, const Pose2& start, RobotDescription& robot,
                                       const std::optional<drivers::BaseReading>& checkpoint_reading) {
    const drivers::RobotRosi rosi = robot_rosi(robot_file);
    const auto base_device = opened("the robot file", [&] { return drivers::read_robot_base_device(robot_file); });
    if (!base_device) throw InputError(robot_file + ": no base_device: section, so no base to drive (docs/ROBOT.md)");
    OpenedCamera opened_camera = open_camera_device(robot_file);
    std::unique_ptr<nbv::Camera> camera;
    if (opened_camera.camera) {
        robot.camera = opened_camera.device->intrinsics.pinhole;  // the device's own, its lens removed
        spdlog::info("the camera {}", opened_camera.device->source);
        camera = std::move(opened_camera.camera);
    } else {
        spdlog::warn("{} names no camera_device: the images stay uncoloured", robot_file);
        camera = std::make_unique<NoCamera>(robot.camera);
    }
    std::unique_ptr<DepthScanner> scanner = open_image_scanner(rosi);
    spdlog::info("the base on {}", base_device->port);
    auto base = opened("the base", [&] {
        return std::make_unique<drivers::LineBase>(drivers::line_base_config(*base_device, robot, start));
    });
    auto rig = std::make_unique<DeviceRig>(std::move(scanner), std::move(camera), std::move(base));
    if (checkpoint_reading) rig->measure_motion_since(*checkpoint_reading, base_device->answer_margin_s);
    return rig;
}

std::unique_ptr<ExploreRig> ros_rig(const Pose2& start, RobotDescription& robot,
                                    const std::optional<Pose2>& checkpoint_odometry, const RosRigOptions& options) {
#ifdef NBV_HAVE_ROS
    auto rig = std::make_unique<RosRig>(drivers::RosNode::start("nbv_station"), start, robot, options);
    if (!options.record_bag.empty()) rig->record(options.record_bag, options.ros);
    spdlog::info("ROS: the {}, the camera on {}, the base {}",
                 !options.ros.cloud_topic.empty() ? "scanner's sweeps on " + options.ros.cloud_topic
                 : options.ros.angles_from_tf     ? std::string("LMS lines on scan and the unit's motion from tf")
                                              : std::string("RoSi on scan and joint_states"),
                 options.ros.camera_raw_topic.empty() ? std::string("camera/image_rect_color")
                                                  : options.ros.camera_raw_topic + " (raw: undistorted by its CameraInfo)",
                 options.ros.goals ? "by goals on move_base_simple/goal, their ends on move_base/status" : "on cmd_vel and odom");
    if (checkpoint_odometry) rig->measure_motion_since(*checkpoint_odometry, 2.0);
    return rig;
#else
    (void)start, (void)robot, (void)checkpoint_odometry, (void)options;
    throw InputError("--ros: this station was built without ROS 1 (roscpp not found; scripts/setup.sh installs it)");
#endif
}

}  // namespace nbv::station
