#include "nbv/drivers/ros/session_bag.hpp"

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <nlohmann/json.hpp>

#include "nbv/engine/math/angles.hpp"
#include "camera_conversions.hpp"
#include "camera_undistortion.hpp"
#include "cloud_conversions.hpp"
#include "nbv/engine/acquisition/cloud_image.hpp"
#include "ros_conversions.hpp"
#include "rosi_lines.hpp"

namespace nbv::drivers {
namespace {

struct Window {
    std::string name;
    double first_s = 0.0, last_s = 0.0;
    double picture_s = 0.0;  ///< 0: none marked
};

struct BagContents {
    std::vector<sensor_msgs::LaserScan::ConstPtr> lines;
    std::vector<sensor_msgs::JointState::ConstPtr> joints;
    std::vector<std::pair<double, Pose2>> odometry;  ///< stamp, pose
    std::vector<Window> windows;
    tf2::BufferCore tf{ros::Duration(1e6)};  ///< the bag's /tf and /tf_static, all of it
    int tf_messages = 0;
};

/// A topic as a bag names it: relative names are the root namespace's (a recorder's node's).
std::string global(const std::string& topic) { return !topic.empty() && topic[0] == '/' ? topic : "/" + topic; }

void read_contents(const std::filesystem::path& path, const BagTopics& topics, BagContents& c) {
    const std::string scan = global(topics.scan), joint = global(topics.joint), odom = global(topics.odom);
    try {
        rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
        rosbag::View view(bag, rosbag::TopicQuery({scan, joint, odom, global(topics.images), "/tf", "/tf_static"}));
        for (const rosbag::MessageInstance& m : view) {
            if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
                if (auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
                    for (const auto& t : tf->transforms) c.tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
                    ++c.tf_messages;
                }
            } else if (m.getTopic() == scan) {
                if (auto s = m.instantiate<sensor_msgs::LaserScan>()) c.lines.push_back(s);
            } else if (m.getTopic() == joint) {
                if (auto j = m.instantiate<sensor_msgs::JointState>()) c.joints.push_back(j);
            } else if (m.getTopic() == odom) {
                if (auto o = m.instantiate<nav_msgs::Odometry>()) {
                    const auto& p = o->pose.pose;
                    c.odometry.push_back({o->header.stamp.toSec(), {p.position.x, p.position.y, yaw_of(p.orientation)}});
                }
            } else if (auto s = m.instantiate<std_msgs::String>()) {
                const nlohmann::json j = nlohmann::json::parse(s->data, nullptr, false);
                if (j.is_object() && j.contains("name") && j.contains("first_line_s") && j.contains("last_line_s")) {
                    c.windows.push_back({j["name"].get<std::string>(), j["first_line_s"].get<double>(), j["last_line_s"].get<double>(),
                                         j.value("picture_s", 0.0)});
                }
            }
        }
    } catch (const rosbag::BagException& e) {
        throw BagError(path.string() + ": not a readable bag (" + e.what() + ")");
    } catch (const nlohmann::json::exception& e) {
        throw BagError(path.string() + ": a malformed image marker on " + topics.images + " (" + e.what() + ")");
    }
    const auto by_stamp = [](const auto& a, const auto& b) { return a->header.stamp < b->header.stamp; };
    std::stable_sort(c.lines.begin(), c.lines.end(), by_stamp);
    std::stable_sort(c.joints.begin(), c.joints.end(), by_stamp);
    std::stable_sort(c.odometry.begin(), c.odometry.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

/// The unit's angles of the bag's lines from its tf into `track`; the lines without are left
/// out of c.lines.
void angles_from_tf(const std::filesystem::path& path, const BagTopics& topics, BagContents& c, JointTrack& track, BagReport& r) {
    std::string why = "no /tf in the bag";
    std::vector<sensor_msgs::LaserScan::ConstPtr> taken;
    for (const auto& m : c.lines) {
        if (add_angles_from_tf(c.tf, topics.base_frame, *m, r.scanner_mount, track, why) == TfAngles::Taken) {
            taken.push_back(m);
        } else {
            ++r.lines_refused;
        }
    }
    if (taken.empty()) {
        throw BagError(path.string() + ": no line's angles from tf " + topics.base_frame + " -> " + c.lines.front()->header.frame_id +
                       " (" + std::to_string(c.tf_messages) + " tf messages: " + why + ")");
    }
    c.lines = std::move(taken);
}

/// The odometry's last report at or before t_s.
std::optional<Pose2> odometry_at(const std::vector<std::pair<double, Pose2>>& odometry, double t_s) {
    const auto after = std::upper_bound(odometry.begin(), odometry.end(), t_s, [](double t, const auto& o) { return t < o.first; });
    if (after == odometry.begin()) return std::nullopt;
    return std::prev(after)->second;
}

/// Where the base stood still: false where the odometry moved between t0_s and t1_s.
bool still(const std::vector<std::pair<double, Pose2>>& odometry, double t0_s, double t1_s) {
    const std::optional<Pose2> a = odometry_at(odometry, t0_s), b = odometry_at(odometry, t1_s);
    if (!a || !b) return true;  // no odometry: the bag says nothing of motion
    return (a->translation() - b->translation()).norm() < 1e-3 && std::abs(wrap_angle(a->yaw_rad - b->yaw_rad)) < deg_to_rad(0.05);
}

/// The camera's pictures for `images` and its CameraInfo, in one pass over the bag's camera topics:
/// image i takes the picture stamped `wanted[i]`, or where that is 0 the first stamped at or after
/// the image's last line. Each picture is read once and kept only where taken.
void add_pictures(const std::filesystem::path& path, const BagTopics& topics, const std::vector<double>& wanted,
                  std::vector<BagImage>& images, BagReport& r) {
    try {
        rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
        const std::string camera = global(topics.camera), info = global(topics.camera_info);
        rosbag::View view(bag, rosbag::TopicQuery({camera, info}));
        std::optional<Undistortion> undistortion;
        std::string why;
        for (const rosbag::MessageInstance& m : view) {
            if (m.getTopic() == info) {
                if (auto ci = m.instantiate<sensor_msgs::CameraInfo>(); ci && !r.camera) {
                    r.camera = pinhole_of(*ci);
                    r.camera_frame = ci->header.frame_id;
                    if (topics.camera_raw && !(undistortion = Undistortion::of(*ci, why))) {
                        throw BagError(path.string() + ": the raw camera's CameraInfo cannot undistort it: " + why);
                    }
                }
                continue;
            }
            const sensor_msgs::Image::ConstPtr picture = m.instantiate<sensor_msgs::Image>();
            if (!picture) continue;
            const double t = picture->header.stamp.toSec();
            for (std::size_t i = 0; i < images.size(); ++i) {
                const bool marked = wanted[i] > 0 && t == wanted[i];
                const bool first_after = wanted[i] <= 0 && images[i].picture.empty() && t >= images[i].image.stamp_s;
                if (!marked && !first_after) continue;
                images[i].picture = rgb_of(*picture, why);
                // A raw picture before its CameraInfo cannot be undistorted: none.
                if (topics.camera_raw) images[i].picture = undistortion ? undistortion->apply(images[i].picture) : RgbImage{};
            }
        }
    } catch (const rosbag::BagException& e) {
        throw BagError(path.string() + ": not a readable bag (" + e.what() + ")");
    }
}

}  // namespace

std::vector<BagImage> read_bag_images(const std::filesystem::path& path, const BagTopics& topics, const RosiGeometry& geometry,
                                      const RosiMount& mount, BagReport* report) {
    if (!std::filesystem::is_regular_file(path)) throw BagError(path.string() + ": no such file");
    BagContents c;
    read_contents(path, topics, c);
    BagReport r;
    r.lines = static_cast<int>(c.lines.size()), r.odometry = static_cast<int>(c.odometry.size());
    if (c.lines.empty()) throw BagError(path.string() + ": no sensor_msgs/LaserScan on " + global(topics.scan));
    JointTrack track;
    if (topics.angles_from_tf) {
        angles_from_tf(path, topics, c, track, r);
    } else {
        for (const auto& j : c.joints) r.joint_states += track.add(*j, topics.joint_name);
        if (track.size() < 2) {
            throw BagError(path.string() + ": no states of joint '" + topics.joint_name + "' on " + global(topics.joint));
        }
    }
    const LmsSweep sweep = LmsSweep::for_geometry(geometry);
    std::vector<BagImage> images;
    const auto assemble = [&](std::string name, const std::vector<RosiLine>& lines, double stamp_s) {
        BagImage image;
        image.name = std::move(name);
        image.image = assemble_rosi_image(lines, geometry, mount, &image.assembly);
        image.image.stamp_s = stamp_s;
        image.odometry = odometry_at(c.odometry, stamp_s);
        images.push_back(std::move(image));
    };
    const auto usable = [&](const sensor_msgs::LaserScan& m) {
        const bool ok = line_fits(m, sweep) && track.surrounds(m);
        r.lines_refused += !ok;
        return ok;
    };
    if (!c.windows.empty()) {
        r.from_markers = true;
        for (const Window& w : c.windows) {
            std::vector<RosiLine> lines;
            for (const auto& m : c.lines) {
                const double t = m->header.stamp.toSec();
                if (t >= w.first_s && t <= w.last_s && usable(*m)) lines.push_back(track.with_angles(*m));
            }
            if (lines.empty()) throw BagError(path.string() + ": image " + w.name + " has no lines on " + global(topics.scan));
            assemble(w.name, lines, w.last_s);
        }
    } else {
        // A half turn and a row at a time, from lines measured while the base stood still.
        const double turn = kPi + geometry.beta_step_rad;
        std::vector<RosiLine> lines;
        double first_s = 0.0;
        for (const auto& m : c.lines) {
            if (!usable(*m)) continue;
            const double t = m->header.stamp.toSec();
            if (!lines.empty() && !still(c.odometry, first_s, line_end_s(*m))) lines.clear();
            if (lines.empty()) first_s = t;
            lines.push_back(track.with_angles(*m));
            if (std::abs(lines.back().mid_axis_rad() - lines.front().mid_axis_rad()) >= turn) {
                char name[32];
                std::snprintf(name, sizeof name, "scan%03zu", images.size());
                assemble(name, lines, line_end_s(*m));
                lines.clear();
            }
        }
    }
    std::vector<double> wanted(images.size(), 0.0);
    for (std::size_t i = 0; i < images.size() && r.from_markers; ++i) wanted[i] = c.windows[i].picture_s;
    if (!images.empty()) add_pictures(path, topics, wanted, images, r);
    if (const std::optional<Eigen::Isometry3d> camera = r.scanner_mount && !r.camera_frame.empty()
                                                           ? transform_at(c.tf, topics.base_frame, r.camera_frame, ros::Time(0))
                                                           : std::nullopt) {
        r.camera_mount = r.scanner_mount->inverse() * *camera;
    }
    if (report) *report = r;
    if (images.empty()) {
        throw BagError(path.string() + ": no half turn of the unit while the base stood still (" + std::to_string(r.lines) +
                       " lines, " + std::to_string(r.lines_refused) + " refused)");
    }
    return images;
}

std::vector<BagImage> read_bag_sweeps(const std::filesystem::path& path, const BagTopics& topics, const RosiGeometry& geometry,
                                      const Eigen::Isometry3d& T_robot_scanner, BagReport* report) {
    if (!std::filesystem::is_regular_file(path)) throw BagError(path.string() + ": no such file");
    BagContents c;
    read_contents(path, topics, c);
    BagReport r;
    r.odometry = static_cast<int>(c.odometry.size());
    if (topics.cloud.empty()) throw std::invalid_argument("read_bag_sweeps: name the sweeps' topic");
    std::vector<BagImage> images;
    std::vector<double> wanted;  // the marked pictures
    const std::string cloud = global(topics.cloud);
    try {
        // One sweep at a time: a long bag's sweeps cost no memory.
        rosbag::Bag bag(path.string(), rosbag::bagmode::Read);
        rosbag::View view(bag, rosbag::TopicQuery({cloud}));
        std::optional<double> previous_s;
        r.from_markers = !c.windows.empty();
        for (const rosbag::MessageInstance& message : view) {
            const sensor_msgs::PointCloud2::ConstPtr m = message.instantiate<sensor_msgs::PointCloud2>();
            if (!m) continue;
            ++r.sweeps;
            const double t = m->header.stamp.toSec();
            const std::optional<double> began = std::exchange(previous_s, t);
            const auto marked = std::find_if(c.windows.begin(), c.windows.end(), [t](const Window& w) { return w.last_s == t; });
            if (!c.windows.empty() ? marked == c.windows.end() : !began || !still(c.odometry, *began, t)) {
                continue;  // not an image the mission marked; or its beginning unknown, or the base moved
            }
            BagImage image;
            std::string why;
            const SweepProblem problem =
                sweep_image(*m, c.tf, topics.base_frame, T_robot_scanner.inverse(), geometry, image.image, nullptr, why);
            if (problem == SweepProblem::NoPoints) throw BagError(path.string() + ": " + cloud + ": " + why);
            if (problem == SweepProblem::NoTf) continue;
            char name[32];
            std::snprintf(name, sizeof name, "scan%03zu", images.size());
            image.name = marked != c.windows.end() ? marked->name : name;
            wanted.push_back(marked != c.windows.end() ? marked->picture_s : 0.0);
            image.odometry = odometry_at(c.odometry, t);
            images.push_back(std::move(image));
        }
    } catch (const rosbag::BagException& e) {
        throw BagError(path.string() + ": not a readable bag (" + e.what() + ")");
    }
    if (r.sweeps == 0) throw BagError(path.string() + ": no sensor_msgs/PointCloud2 on " + cloud);
    if (images.empty()) {
        throw BagError(path.string() + ": no whole sweep while the base stood still (" + std::to_string(r.sweeps) + " sweeps on " + cloud + ")");
    }
    add_pictures(path, topics, wanted, images, r);
    if (report) *report = r;
    return images;
}

struct SessionBagRecorder::Ros {
    std::mutex mutex;
    rosbag::Bag bag;
    std::size_t messages = 0;
    std::set<std::string> heard;  ///< the topics written to (resolved names)
    std::string images_topic;
    std::vector<ros::Subscriber> subscribers;

    template <typename M>
    void write(const std::string& topic, const M& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        bag.write(topic, ros::Time::now(), m);
        ++messages;
        heard.insert(topic);
    }
    template <typename M>
    void record(ros::NodeHandle& nh, const std::string& topic) {
        const std::string resolved = nh.resolveName(topic);
        subscribers.push_back(nh.subscribe<M>(topic, 400, [this, resolved](const typename M::ConstPtr& m) { write(resolved, *m); }));
    }
};

SessionBagRecorder::SessionBagRecorder(std::shared_ptr<RosNode> node, const std::filesystem::path& path, BagTopics topics)
    : node_(std::move(node)), ros_(std::make_unique<Ros>()) {
    try {
        ros_->bag.open(path.string(), rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
        throw BagError(path.string() + ": cannot write the bag (" + e.what() + ")");
    }
    ros::NodeHandle& nh = node_->handle();
    ros_->images_topic = nh.resolveName(topics.images);
    // The raw inputs, as the robot published them ...
    ros_->record<sensor_msgs::LaserScan>(nh, topics.scan);
    ros_->record<sensor_msgs::JointState>(nh, topics.joint);
    ros_->record<nav_msgs::Odometry>(nh, topics.odom);
    ros_->record<tf2_msgs::TFMessage>(nh, "/tf");
    ros_->record<tf2_msgs::TFMessage>(nh, "/tf_static");  // latched: the mounts, once
    ros_->record<sensor_msgs::Image>(nh, topics.camera);
    ros_->record<sensor_msgs::CameraInfo>(nh, topics.camera_info);
    if (!topics.cloud.empty()) ros_->record<sensor_msgs::PointCloud2>(nh, topics.cloud);
    // ... and what the mission made of them.
    ros_->record<nav_msgs::OccupancyGrid>(nh, "grid");
    ros_->record<std_msgs::String>(nh, "mission_events");
}

SessionBagRecorder::~SessionBagRecorder() {
    ros_->subscribers.clear();  // no callback writes after this
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    ros_->bag.close();
}

void SessionBagRecorder::image(const std::string& name, const RosImageWindow& window, double picture_s) {
    nlohmann::json marker{{"name", name}, {"first_line_s", window.first_line_s}, {"last_line_s", window.last_line_s}};
    if (picture_s > 0) marker["picture_s"] = picture_s;
    std_msgs::String m;
    m.data = marker.dump();
    ros_->write(ros_->images_topic, m);
}

std::vector<std::string> SessionBagRecorder::wait_for(const std::vector<std::string>& topics, double wait_s) const {
    ros::NodeHandle& nh = node_->handle();
    std::vector<std::string> resolved;
    for (const std::string& t : topics) resolved.push_back(nh.resolveName(t));
    std::vector<std::string> missing;
    for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);;
         std::this_thread::sleep_for(std::chrono::milliseconds(10))) {
        missing.clear();
        {
            const std::lock_guard<std::mutex> lock(ros_->mutex);
            for (std::size_t k = 0; k < topics.size(); ++k) {
                if (!ros_->heard.count(resolved[k])) missing.push_back(topics[k]);
            }
        }
        if (missing.empty() || std::chrono::steady_clock::now() >= until) return missing;
    }
}

std::size_t SessionBagRecorder::messages() const {
    const std::lock_guard<std::mutex> lock(ros_->mutex);
    return ros_->messages;
}

}  // namespace nbv::drivers
