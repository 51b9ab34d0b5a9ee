#include "nbv/drivers/io/robot_files.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "parse_support.hpp"
#include "yaml_section.hpp"
#include "yaml_subset.hpp"

namespace nbv::drivers {
namespace {

using nlohmann::json;

/// R = Rz(yaw) Ry(pitch) Rx(roll), degrees.
Eigen::Matrix3d rpy(const Eigen::Vector3d& deg) {
    return (Eigen::AngleAxisd(deg_to_rad(deg.z()), Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(deg_to_rad(deg.y()), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(deg_to_rad(deg.x()), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

Eigen::Vector3d rpy_deg_of(const Eigen::Matrix3d& R) {
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
    return Eigen::Vector3d(rad_to_deg(roll), rad_to_deg(pitch), rad_to_deg(yaw));
}

Eigen::Isometry3d mount(Section& parent, const std::string& key, const Eigen::Isometry3d& value,
                        const Eigen::Matrix3d& axes, const std::filesystem::path& path, PinholeCamera* camera) {
    if (!parent.has(key)) return value;
    Section s(parent.node(key), parent.child(key), path);
    const Eigen::Vector3d t0 = value.translation();
    const Eigen::Vector3d r0 = rpy_deg_of(value.linear() * axes.transpose());
    const auto t = s.numbers("position_m", 3, {t0.x(), t0.y(), t0.z()}, -5.0, 5.0);
    const auto r = s.numbers("rpy_deg", 3, {r0.x(), r0.y(), r0.z()}, -180.0, 180.0);
    if (camera != nullptr) {
        const auto size = s.numbers("size_px", 2, {double(camera->width_px), double(camera->height_px)}, 16, 16384);
        const auto f = s.numbers("focal_px", 2, {camera->fx_px, camera->fy_px}, 1.0, 1e6);
        const auto c = s.numbers("centre_px", 2, {camera->cx_px, camera->cy_px}, -1e6, 1e6);
        camera->width_px = static_cast<int>(size[0]);
        camera->height_px = static_cast<int>(size[1]);
        camera->fx_px = f[0], camera->fy_px = f[1], camera->cx_px = c[0], camera->cy_px = c[1];
    }
    s.finish();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rpy(Eigen::Vector3d(r[0], r[1], r[2])) * axes;
    T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
    return T;
}

void footprint(Section& top, RobotDescription& robot) {
    if (top.has("footprint_polygon_m")) {
        if (top.has("footprint_radius_m")) throw top.error("footprint_radius_m", "and footprint_polygon_m exclude each other");
        const json& poly = top.node("footprint_polygon_m");
        if (!poly.is_array() || poly.size() < 3) throw top.error("footprint_polygon_m", "must list at least 3 [x, y] corners");
        robot.footprint_polygon_m.clear();
        double radius = 0.0;
        for (const json& corner : poly) {
            const auto xy = top.list(corner, "footprint_polygon_m", 2, -2.0, 2.0);
            robot.footprint_polygon_m.emplace_back(xy[0], xy[1]);
            radius = std::max(radius, robot.footprint_polygon_m.back().norm());
        }
        if (radius < 0.1) throw top.error("footprint_polygon_m", "must reach at least 0.1 m from the origin");
        robot.footprint_radius_m = radius;
    } else {
        robot.footprint_radius_m = top.number("footprint_radius_m", robot.footprint_radius_m, 0.1, 2.0);
    }
}

void body(Section& top, RobotDescription& robot) {
    if (!top.has("body_boxes_m")) return;
    const json& boxes = top.node("body_boxes_m");
    if (!boxes.is_array()) throw top.error("body_boxes_m", "must be a list of [x0, y0, z0, x1, y1, z1] boxes");
    robot.body_robot.clear();
    for (const json& b : boxes) {
        const auto v = top.list(b, "body_boxes_m", 6, -5.0, 5.0);
        const AxisBox box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
        if (!(box.min.array() < box.max.array()).all()) throw top.error("body_boxes_m", "needs x0 < x1, y0 < y1, z0 < z1");
        robot.body_robot.push_back(box);
    }
}

}  // namespace

RobotDescription parse_robot_file(const std::string& text, const std::filesystem::path& path) {
    const json doc = parse_yaml_subset(text, path);
    RobotDescription robot;
    Section top(doc, "", path);
    if (top.has("name")) {
        if (!top.node("name").is_string()) throw top.error("name", "must be a text");
        robot.name = top.node("name").get<std::string>();
    }
    footprint(top, robot);
    robot.height_m = top.number("height_m", robot.height_m, 0.2, 3.0);
    robot.step_height_m = top.number("step_height_m", robot.step_height_m, 0.0, 0.3);
    if (!(robot.step_height_m < robot.height_m)) throw top.error("step_height_m", "must be below height_m");
    body(top, robot);
    robot.T_robot_scanner = mount(top, "scanner", robot.T_robot_scanner, scanner_axes_in_robot(), path, nullptr);
    robot.T_scanner_camera = mount(top, "camera", robot.T_scanner_camera, camera_axes_in_scanner(), path, &robot.camera);
    if (top.has("base")) {
        Section base(top.node("base"), "base", path);
        robot.max_speed_mps = base.number("max_speed_mps", robot.max_speed_mps, 0.01, 1.5);
        robot.max_turn_rate_rad_s =
            deg_to_rad(base.number("max_turn_rate_deg_s", rad_to_deg(robot.max_turn_rate_rad_s), 1.0, 360.0));
        base.finish();
    }
    if (top.has("odometry")) {
        Section o(top.node("odometry"), "odometry", path);
        OdometryNoise& n = robot.odometry;
        n.distance_sigma_per_m = o.number("distance_sigma_per_m", n.distance_sigma_per_m, 0.0, 0.5);
        n.heading_sigma_rad_per_m =
            deg_to_rad(o.number("heading_sigma_deg_per_m", rad_to_deg(n.heading_sigma_rad_per_m), 0.0, 30.0));
        n.turn_sigma_per_rad = o.number("turn_sigma_per_rad", n.turn_sigma_per_rad, 0.0, 0.5);
        o.finish();
    }
    robot.image_time_s = top.number("image_time_s", robot.image_time_s, 0.1, 600.0);
    top.has("rosi");           // the real RoSi's devices: read by read_robot_rosi (rosi_files.hpp)
    top.has("camera_device");  // the real camera: read_robot_camera_device (camera_device_files.hpp)
    top.has("base_device");    // the real base: read_robot_base_device (base_device_files.hpp)
    top.finish();
    return robot;
}

RobotDescription read_robot_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw parse::error_at(path, 0, "not a readable robot file");
    return parse_robot_file(parse::read_all(path), path);
}

RobotDescription read_session_robot(const std::filesystem::path& session) {
    const std::filesystem::path file = session / "robot.yaml";
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) return RobotDescription{};
    return read_robot_file(file);
}

}  // namespace nbv::drivers

namespace nbv::drivers {
namespace {

std::string g(double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.9g", std::abs(v) < 1e-12 ? 0.0 : v);
    return b;
}
std::string list(std::initializer_list<double> v) {
    std::string s = "[";
    for (double x : v) s += (s.size() > 1 ? ", " : "") + g(x);
    return s + "]";
}
std::string mount_text(const Eigen::Isometry3d& T, const Eigen::Matrix3d& axes) {
    const Eigen::Vector3d t = T.translation(), r = rpy_deg_of(T.linear() * axes.transpose());
    return "  position_m: " + list({t.x(), t.y(), t.z()}) + "\n  rpy_deg: " + list({r.x(), r.y(), r.z()}) + "\n";
}

}  // namespace

std::string robot_file_text(const RobotDescription& r) {
    std::string s = "# nbv-station robot file (docs/ROBOT.md): metres, degrees where a key says _deg\n";
    s += "name: \"" + r.name + "\"\n";
    if (r.footprint_polygon_m.empty()) {
        s += "footprint_radius_m: " + g(r.footprint_radius_m) + "\n";
    } else {
        s += "footprint_polygon_m: [";
        for (std::size_t i = 0; i < r.footprint_polygon_m.size(); ++i) {
            s += (i ? ", " : "") + list({r.footprint_polygon_m[i].x(), r.footprint_polygon_m[i].y()});
        }
        s += "]\n";
    }
    s += "height_m: " + g(r.height_m) + "\nstep_height_m: " + g(r.step_height_m) + "\nbody_boxes_m:\n";
    for (const AxisBox& b : r.body_robot) {
        s += "  - " + list({b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()}) + "\n";
    }
    s += "scanner:\n" + mount_text(r.T_robot_scanner, scanner_axes_in_robot());
    s += "camera:\n" + mount_text(r.T_scanner_camera, camera_axes_in_scanner());
    s += "  size_px: " + list({double(r.camera.width_px), double(r.camera.height_px)}) + "\n";
    s += "  focal_px: " + list({r.camera.fx_px, r.camera.fy_px}) + "\n";
    s += "  centre_px: " + list({r.camera.cx_px, r.camera.cy_px}) + "\n";
    s += "base:\n  max_speed_mps: " + g(r.max_speed_mps) + "\n  max_turn_rate_deg_s: " +
         g(rad_to_deg(r.max_turn_rate_rad_s)) + "\n";
    s += "odometry:\n  distance_sigma_per_m: " + g(r.odometry.distance_sigma_per_m) +
         "\n  heading_sigma_deg_per_m: " + g(rad_to_deg(r.odometry.heading_sigma_rad_per_m)) +
         "\n  turn_sigma_per_rad: " + g(r.odometry.turn_sigma_per_rad) + "\n";
    s += "image_time_s: " + g(r.image_time_s) + "\n";
    return s;
}

}  // namespace nbv::drivers
