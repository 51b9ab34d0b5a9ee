#pragma once
// Sessions as ROS bags (rosbag_storage, no ROS master needed to read one):
// - SessionBagRecorder writes what a mission on a ROS robot received (the RoSi's LaserScan lines
//   and joint states, odometry, tf, the camera's images and CameraInfo) and what it published
//   (the grid, its events), and on `nbv/images` one std_msgs/String per image: JSON
//   {"name", "first_line_s", "last_line_s", "picture_s"}, the lines that image took and the stamp of
//   the camera's picture that coloured it (where there was one).
// - read_bag_images assembles the depth images of a bag: where it holds such markers, from
//   exactly the lines each image took (the same image, bit for bit); else, as from any robot's
//   bag, a half turn of the unit at a time while the odometry stood still. The unit's angles come
//   from its joint states, or from the bag's /tf and /tf_static as RosScanner reads them live;
//   with tf, a tilting unit's lines (tilt_lines.hpp) make an image of each marker's lines, else
//   of each stroke while the odometry stood still.
//   Each image comes with the odometry at its end, the guess a replay registers it from, and the
//   camera's picture: the marked one, else the first stamped at or after the image's last line
//   (as a mission takes it).
// - read_bag_sweeps makes one image of each whole sweep (sensor_msgs/PointCloud2) taken while
//   the odometry stood still, as RosCloudScanner does live.
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nbv/drivers/ros/ros_node.hpp"
#include "nbv/drivers/ros/ros_scanner.hpp"
#include "nbv/engine/acquisition/camera_model.hpp"
#include "nbv/engine/acquisition/depth_image.hpp"
#include "nbv/engine/acquisition/rosi_assembly.hpp"
#include "nbv/engine/math/pose2.hpp"

namespace nbv::drivers {

/// A bag that cannot be read or written, or holds nothing to assemble: names the file and why.
class BagError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Where a bag's RoSi and base are (the defaults: what `station sim-robot --ros` publishes and
/// `station explore --ros` listens to).
struct BagTopics {
    std::string scan = "scan";
    std::string joint = "joint_states";
    std::string joint_name = "rosi_joint";
    std::string odom = "odom";
    std::string images = "nbv/images";
    std::string camera = "camera/image_rect_color";
    std::string camera_info = "camera/camera_info";
    bool camera_raw = false;  ///< the camera's pictures are raw: undistorted by its CameraInfo (as RosCamera's)
    /// The unit's angles from the bag's /tf and /tf_static (the laser frame in base_frame)
    /// instead of its joint states.
    bool angles_from_tf = false;
    std::string base_frame = "base_link";
    /// Not empty: the sweeps' topic (sensor_msgs/PointCloud2), recorded, and read by read_bag_sweeps.
    std::string cloud;
};

struct BagImage {
    std::string name;
    DepthImage image;                ///< stamped with its last line's time
    std::optional<Pose2> odometry;   ///< the base's at stamp_s, where the bag has odometry
    RgbImage picture;                ///< empty where the bag has none for it
    RosiAssemblyReport assembly;
};

struct BagReport {
    int lines = 0, joint_states = 0, odometry = 0;
    int lines_refused = 0;     ///< lines of another geometry, or without angles
    bool from_markers = false; ///< the images are the ones nbv/images names
    std::optional<PinholeCamera> camera;  ///< from the bag's first CameraInfo
    /// With angles from tf: the scanner's mount they are about (rosi_frames.hpp); the camera's
    /// in it where tf has the CameraInfo's frame.
    std::optional<Eigen::Isometry3d> scanner_mount, camera_mount;
    std::string camera_frame;  ///< the first CameraInfo's
    int sweeps = 0;            ///< read_bag_sweeps: on the topic
    bool tilting = false;      ///< with angles from tf: a tilting unit's lines (each image one stroke)
};

/// The images of `bag` for `geometry` and `mount`. Throws BagError where the file is not a bag,
/// holds no lines or joint states on the topics named, or no image could be assembled.
std::vector<BagImage> read_bag_images(const std::filesystem::path& bag, const BagTopics& topics,
                                      const RosiGeometry& geometry, const RosiMount& mount, BagReport* report = nullptr);

/// The images of `bag`'s sweeps on topics.cloud for `geometry`, about the scanner mount
/// `T_robot_scanner` (in topics.base_frame; a sweep in another frame is moved by the bag's tf):
/// each sweep after which the odometry had stood still since the one before; where the bag has
/// nbv/images markers, exactly the sweeps they name (stamped last_line_s). Throws BagError
/// where the file is not a bag, holds no sweeps there, or none was taken standing still.
std::vector<BagImage> read_bag_sweeps(const std::filesystem::path& bag, const BagTopics& topics, const RosiGeometry& geometry,
                                      const Eigen::Isometry3d& T_robot_scanner, BagReport* report = nullptr);

class SessionBagRecorder {
public:
    /// Starts recording into `path` (replaced). Throws BagError where it cannot be opened.
    SessionBagRecorder(std::shared_ptr<RosNode> node, const std::filesystem::path& path, BagTopics topics = {});
    ~SessionBagRecorder();  ///< closes the bag
    SessionBagRecorder(const SessionBagRecorder&) = delete;
    SessionBagRecorder& operator=(const SessionBagRecorder&) = delete;

    /// Marks image `name` as the lines of `window`, coloured by the picture stamped `picture_s`
    /// (0: none), on topics.images.
    void image(const std::string& name, const RosImageWindow& window, double picture_s = 0.0);
    /// Waits up to `wait_s` until a message has come on each of `topics` (as the mission names
    /// them: "scan", "/tf"): a recorder that subscribed after the mission's own subscribers would
    /// otherwise miss the first image's first lines, and its replay would differ from the
    /// mission. Returns the topics on which nothing came.
    std::vector<std::string> wait_for(const std::vector<std::string>& topics, double wait_s) const;
    /// Messages written so far.
    std::size_t messages() const;

private:
    struct Ros;
    std::shared_ptr<RosNode> node_;
    std::unique_ptr<Ros> ros_;
};

}  // namespace nbv::drivers
