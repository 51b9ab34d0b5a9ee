#pragma once
// A scanner on ROS that gives whole sweeps as sensor_msgs/PointCloud2 (an assembler's output,
// laser_assembler's or a driver's, of a rotating or tilting 2D scanner: any scan pattern,
// organised or not) behind the engine's DepthScanner. An image is the first sweep that began
// after it was asked for (the cloud after the next one: assemblers send their sweeps back to
// back, each stamped at its end), moved into the robot's frame by tf at its stamp (the robot
// stands still) and into the scanner frame by the scanner's mount, its ranges recomputed about
// the scanner's origin and its points put into the engine's cells (cloud_image.hpp: the forward
// hemisphere). Fields x, y, z (float32) and, where present, intensity (float32; in [0, 1] as it
// is, scaled by the sweep's largest where that is above 1) as the remission.
#include <Eigen/Geometry>
#include <atomic>
#include <memory>
#include <string>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/engine/acquisition/cloud_image.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

struct RosCloudScannerConfig {
    std::string cloud_topic = "cloud";
    std::string base_frame = "base_link";  ///< the robot's frame the mount is given in
    /// The image's cells: 1 x 1 deg, as RosScanner's (an LMS's 1 deg lines); finer cells than the
    /// sweep's spacing leave gaps the triangulation does not bridge.
    RosiGeometry geometry = [] {
        RosiGeometry g;
        g.alpha_step_rad = 0.017453292519943295;
        return g;
    }();
    double image_timeout_s = 30.0;         ///< the longest two sweeps may take
    double tf_wait_s = 1.0;                ///< for the cloud's frame at its stamp

    void validate() const;  ///< std::invalid_argument naming the first bad value
};

class RosCloudScanner final : public DepthScanner {
public:
    /// `T_robot_scanner`: the scanner's mount (its origin the sweeps' centre, the engine's axes).
    RosCloudScanner(std::shared_ptr<RosNode> node, RosCloudScannerConfig config, const Eigen::Isometry3d& T_robot_scanner);
    ~RosCloudScanner() override;
    RosCloudScanner(const RosCloudScanner&) = delete;
    RosCloudScanner& operator=(const RosCloudScanner&) = delete;

    const RosiGeometry& geometry() const override { return config_.geometry; }
    Acquisition acquire() override;
    void interrupt() override { interrupted_.store(true); }
    /// What the last image made of its sweep's points.
    CloudImageReport last_report() const { return report_; }
    /// The stamp of the last image's sweep (0 before any).
    double last_stamp_s() const { return last_stamp_s_; }

private:
    struct Ros;
    std::shared_ptr<RosNode> node_;
    RosCloudScannerConfig config_;
    Eigen::Isometry3d T_scanner_robot_;
    std::unique_ptr<Ros> ros_;
    std::atomic<bool> interrupted_{false};
    CloudImageReport report_;
    double last_stamp_s_ = 0.0;
};

}  // namespace nbv::drivers
