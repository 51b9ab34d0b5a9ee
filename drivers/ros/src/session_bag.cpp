#include "nbv/drivers/ros/session_bag.hpp"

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
#include <cmath>
#include <utility>
#include <nlohmann/json.hpp>

#include "nbv/engine/math/angles.hpp"
#include "camera_conversions.hpp"
#include "camera_undistortion.hpp"
#include "cloud_conversions.hpp"
#include "nbv/engine/acquisition/cloud_image.hpp"
#include "ros_conversions.hpp"
#include "rosi_frames.hpp"
#include "rosi_lines.hpp"
#include "tilt_lines.hpp"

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
        if (add_angles_from_tf(c.tf, topics.base_frame, *m, r.scanner_mount, track, why) == TfLine::Taken) {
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

namespace {

/// The image of `lines` (stamped stamp_s), with the odometry then.
BagImage bag_image(std::string name, DepthImage image, double stamp_s, const BagContents& c) {
    BagImage b;
    b.name = std::move(name);
    b.image = std::move(image);
    b.image.stamp_s = stamp_s;
    b.odometry = odometry_at(c.odometry, stamp_s);
    return b;
}

std::string stop_name(std::size_t i) {
    char name[32];
    std::snprintf(name, sizeof name, "scan%03zu", i);
    return name;
}

/// The RoSi's images: its lines with the unit's angles (from tf or the joint's states).
std::vector<BagImage> rosi_images(const std::filesystem::path& path, const BagTopics& topics, BagContents& c,
                                  const RosiGeometry& geometry, const RosiMount& mount, BagReport& r) {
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
        RosiAssemblyReport assembly;
        DepthImage image = assemble_rosi_image(lines, geometry, mount, &assembly);
        images.push_back(bag_image(std::move(name), std::move(image), stamp_s, c));
        images.back().assembly = assembly;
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
        return images;
    }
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
            assemble(stop_name(images.size()), lines, line_end_s(*m));
            lines.clear();
        }
    }
    return images;
}

/// How the bag's unit turns (from two of its lines a quarter second apart), where tf has them.
std::optional<std::pair<UnitMotion, Eigen::Isometry3d>> bag_unit_motion(const BagContents& c, const std::string& base) {
    std::optional<Eigen::Isometry3d> first;
    double first_s = 0.0;
    for (const auto& m : c.lines) {
        const auto T = transform_at(c.tf, base, m->header.frame_id, m->header.stamp);
        if (!T) continue;
        if (!first) {
            first = T, first_s = m->header.stamp.toSec();
        } else if (m->header.stamp.toSec() >= first_s + 0.25) {
            if (const std::optional<UnitMotion> motion = unit_motion(*first, *T)) return std::pair{*motion, *T};
            first = T, first_s = m->header.stamp.toSec();
        }
    }
    return std::nullopt;
}

/// A tilting unit's images (tilt_lines.hpp): the lines each marker names, else one stroke at each
/// stop.
std::vector<BagImage> tilt_images(const std::filesystem::path& path, const BagTopics& topics, const BagContents& c,
                                  const RosiGeometry& geometry, const UnitMotion& motion, const Eigen::Isometry3d& T_ref, BagReport& r) {
    const std::optional<Eigen::Isometry3d> scanner = tilt_scanner_frame(motion, T_ref);
    if (!scanner) throw BagError(path.string() + ": the unit turns about the vertical with its middle beam within 25 deg of it");
    r.scanner_mount = *scanner;
    const auto sweep = [&] { return TiltSweep(*scanner, motion.axis, T_ref, 0.5 * geometry.alpha_step_rad); };
    std::vector<BagImage> images;
    if (!c.windows.empty()) {
        r.from_markers = true;
        for (const Window& w : c.windows) {
            TiltSweep s = sweep();
            for (const auto& m : c.lines) {
                const double t = m->header.stamp.toSec();
                if (t < w.first_s || t > w.last_s) continue;
                const LinePoses poses = line_poses_from_tf(c.tf, topics.base_frame, *m);
                const bool taken = poses.outcome == TfLine::Taken;
                if (taken) s.add_all(*m, poses.begin, poses.end);
                r.lines_refused += !taken;
            }
            if (s.lines() == 0) throw BagError(path.string() + ": image " + w.name + " has no lines on " + global(topics.scan));
            images.push_back(bag_image(w.name, s.image(geometry), w.last_s, c));
        }
        return images;
    }
    // A stroke at a time, from lines measured while the base stood still.
    std::optional<TiltSweep> s;
    double first_s = 0.0, last_end_s = 0.0;  // the sweep's first line, the last line taken
    for (const auto& m : c.lines) {
        const LinePoses poses = line_poses_from_tf(c.tf, topics.base_frame, *m);
        const bool taken = poses.outcome == TfLine::Taken;
        r.lines_refused += !taken;
        if (!taken) continue;
        if (s && !still(c.odometry, first_s, line_end_s(*m))) s.reset();
        if (s && s->add(*m, poses.begin, poses.end)) {  // whole without this line: it begins the next
            images.push_back(bag_image(stop_name(images.size()), s->image(geometry), last_end_s, c));
            s.reset();
        }
        if (!s) {
            s = sweep(), first_s = m->header.stamp.toSec();
            s->add(*m, poses.begin, poses.end);
        }
        last_end_s = line_end_s(*m);
    }
    return images;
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
    // With tf, the unit may be a tilting one: its plane turned about another axis than its beam.
    const auto motion = topics.angles_from_tf ? bag_unit_motion(c, topics.base_frame) : std::nullopt;
    r.tilting = motion && !motion->first.about_beam;
    std::vector<BagImage> images = r.tilting ? tilt_images(path, topics, c, geometry, motion->first, motion->second, r)
                                             : rosi_images(path, topics, c, geometry, mount, r);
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
        throw BagError(path.string() + (r.tilting ? ": no whole stroke" : ": no half turn") + " of the unit while the base stood still (" +
                       std::to_string(r.lines) +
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

}  // namespace nbv::drivers
