#pragma once
// What `station explore` runs a mission on: the simulated robot in a world (its truth kept for
// evaluation), or the robot file's real devices (`--devices`: the RoSi, the camera where the file
// names one, the serial base), which know no truth. The mission sees the same interfaces either way.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "nbv/drivers/base/line_base.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/robot_description.hpp"
#include "run_options.hpp"
#include "web/station_backend.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::station {

class ExploreRig {
public:
    virtual ~ExploreRig() = default;
    virtual DepthScanner& scanner() = 0;
    virtual nbv::Camera& camera() = 0;  // (station has a render Camera of its own)
    virtual MobileBase& base() = 0;
    /// The robot's true pose now: the simulator's; nullopt on real devices.
    virtual std::optional<Pose2> true_pose() const = 0;
    /// What resume.json keeps of the robot beside the mission's checkpoint: {"simulator":
    /// {"true_pose": [x, y, yaw_rad], "counters": {...}}}, or on devices {"devices": {"base":
    /// {"pose": [x, y, yaw_rad], "clock_s"}}}, on ROS {"ros": {"odom": [x, y, yaw_rad]}}: the
    /// robot's own last odometry report (it goes on counting while the station restarts).
    virtual nlohmann::json checkpoint_state() const = 0;
    /// How far the robot moved after the checkpoint it was resumed from, in its own frame (the
    /// base's odometry went on counting while the station was down); identity where not known.
    virtual Pose2 moved_since_checkpoint() const { return {}; }
    /// After each executed step: shows the mission where the robot's world can see it (a ROS
    /// robot publishes the model, grid, markers, events and map -> odom); nothing elsewhere.
    virtual void show(const Mission& mission) { (void)mission; }
    /// Each image the mission registered (a ROS robot's recorder marks the lines it took).
    virtual void image_taken(const TakenImage& image) { (void)image; }
    /// The operator's commands from the robot's world too (a ROS robot's operator/ topics), to
    /// `backend` (the web station's loop) while the returned handle is held; null where none.
    virtual std::shared_ptr<void> take_commands(StationBackend& backend) { (void)backend; return nullptr; }
};

/// The simulated robot placed at `start` in `world` (std::invalid_argument where it cannot stand).
std::unique_ptr<ExploreRig> simulated_rig(const drivers::WorldMesh& world, const Pose2& start, const RobotDescription& robot,
                                          const drivers::SimulationConfig& config);

/// The devices `robot_file` names: its rosi: section (needed), camera_device (optional: without
/// one the images stay uncoloured) and base_device (needed), the base's odometry starting at
/// `start`. Resumed, `checkpoint_reading` is the base's report the checkpoint kept: the rig
/// waits for the base's first report and measures the motion since (moved_since_checkpoint;
/// none where the base's clock went back: it restarted too). `robot`'s camera takes the camera
/// device's intrinsics. InputError naming the file, the section or the device that cannot be opened.
std::unique_ptr<ExploreRig> device_rig(const std::string& robot_file, const Pose2& start, RobotDescription& robot,
                                       const std::optional<drivers::BaseReading>& checkpoint_reading = std::nullopt);

struct RosRigOptions {
    /// Not empty: the session is recorded there too (session_bag.hpp; InputError where it cannot
    /// be written).
    std::string record_bag;
    RosRobotOptions ros;
    /// No robot file was given (nor is a session resumed): where the master has a
    /// `robot_description` (the robot's URDF), `robot` takes its body, footprint and height from
    /// it (urdf_robot.hpp; InputError where it cannot be read).
    bool body_from_description = false;
};

/// A ROS 1 robot (docs/ROS.md): its RoSi's LaserScan lines and JointState on `scan` and
/// `joint_states`, its camera on camera/image_rect_color with camera/camera_info (`robot`'s
/// camera takes its intrinsics; none within 3 s: uncoloured images), its base by cmd_vel and odom
/// (or goals) at `robot`'s speeds, the odometry starting at `start`. Resumed, `checkpoint_odometry`
/// is the base's odom pose the checkpoint kept (the motion since is measured as on devices).
/// InputError where the station was built without ROS; the master not answering is a
/// runtime_error naming it.
std::unique_ptr<ExploreRig> ros_rig(const Pose2& start, RobotDescription& robot,
                                    const std::optional<Pose2>& checkpoint_odometry = std::nullopt,
                                    const RosRigOptions& options = {});

}  // namespace nbv::station
