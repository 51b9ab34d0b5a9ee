#pragma once
// The interfaces through which the engine sees its robot. Simulated and real drivers implement
// the same ones; the engine only ever gets sensor data and odometry, never the truth.
//
// Devices fail as data, not by throwing: each request says how it ended (DeviceStatus), and a
// request under way can be interrupted from another thread (the operator's stop, Ctrl-C).
#include <string>

#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/acquisition/depth_image.hpp"
#include "nbv/engine/math/pose2.hpp"

namespace nbv {

/// How a device's request ended.
enum class DeviceStatus {
    Ok,           ///< done (a motion may still have been stopped by a contact: MotionResult)
    Interrupted,  ///< interrupt() ended it early: an image is discarded, a motion stopped where it was
    Timeout,      ///< the device did not answer in time; it may answer the next request
    DeviceLost,   ///< the device is gone (unplugged, powered off, its driver died)
};
/// "ok", "interrupted", "timeout", "device lost".
const char* to_string(DeviceStatus status);

/// One depth image, or why there is none.
struct Acquisition {
    DeviceStatus status = DeviceStatus::Ok;
    std::string detail;  ///< the driver's words where not Ok
    DepthImage image;    ///< empty unless Ok
    bool ok() const { return status == DeviceStatus::Ok; }
};

class DepthScanner {
public:
    virtual ~DepthScanner() = default;
    virtual const RosiGeometry& geometry() const = 0;
    /// Takes one depth image from where the robot stands now.
    virtual Acquisition acquire() = 0;
    /// From any thread: the image under way, and every later one, ends at once as Interrupted
    /// (the mission is stopping). Sticky: a driver never takes an image after it.
    virtual void interrupt() = 0;
};

class Camera {
public:
    virtual ~Camera() = default;
    virtual const PinholeCamera& intrinsics() const = 0;
    virtual RgbImage capture() = 0;
};

struct MotionResult {
    bool completed = false;
    std::string reason;         ///< why a motion was refused; empty when completed
    double duration_s = 0.0;    ///< time the motion took
    /// Of a translation: how far the robot drove (m, as commanded; the odometry reports its own
    /// measure). All of it when completed; up to where it stopped when refused.
    double moved_m = 0.0;
    /// Of a translation the base's collision check refused: how far along it the robot's centre
    /// could not go on (m, the base's own sensing). Negative where not known.
    double blocked_after_m = -1.0;
    /// ... and in which direction from there the contact lies (rad, relative to the heading;
    /// 0: straight ahead), as a bumper ring or a safety field senses it.
    double contact_bearing_rad = 0.0;
    /// Ok also where a contact stopped the motion (completed false, blocked_after_m set); else
    /// the device's failure or the interrupt (then moved_m says how far it got).
    DeviceStatus status = DeviceStatus::Ok;
};

class MobileBase {
public:
    virtual ~MobileBase() = default;
    /// Turns in place by angle_rad (positive: counter-clockwise).
    virtual MotionResult rotate(double angle_rad) = 0;
    /// Drives straight ahead by distance_m (negative: backwards).
    virtual MotionResult translate(double distance_m) = 0;
    /// The pose integrated from the wheels, starting at the pose the robot was placed at.
    virtual Pose2 odometry() const = 0;
    /// The robot's clock: driving plus sensing time since the start.
    virtual double time_s() const = 0;
    /// From any thread: the motion under way stops where it is, and every later one ends at once,
    /// as Interrupted (the mission is stopping). Sticky.
    virtual void interrupt() = 0;
};

}  // namespace nbv
