#pragma once
// The interfaces through which the engine sees its robot. Simulated and real drivers implement
// the same ones; the engine only ever gets sensor data and odometry, never the truth.
#include <string>

#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/acquisition/depth_image.hpp"
#include "nbv/engine/math/pose2.hpp"

namespace nbv {

class DepthScanner {
public:
    virtual ~DepthScanner() = default;
    virtual const RosiGeometry& geometry() const = 0;
    /// Takes one depth image from where the robot stands now.
    virtual DepthImage acquire() = 0;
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
};

}  // namespace nbv
