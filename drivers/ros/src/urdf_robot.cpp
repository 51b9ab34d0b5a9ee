#include "nbv/drivers/ros/urdf_robot.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace nbv::drivers {
namespace {

Eigen::Isometry3d isometry(const urdf::Pose& p) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    return T;
}

/// Every link's pose in the root link's frame, each joint at zero.
void link_poses(const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& T_root_link,
                std::map<std::string, Eigen::Isometry3d>& poses) {
    poses[link->name] = T_root_link;
    for (const urdf::LinkSharedPtr& child : link->child_links) {
        const Eigen::Isometry3d T_link_child = child->parent_joint ? isometry(child->parent_joint->parent_to_joint_origin_transform)
                                                                   : Eigen::Isometry3d::Identity();
        link_poses(child, T_root_link * T_link_child, poses);
    }
}

/// Points on a circle of `radius_m` about `center` across `axis`, for the footprint's hull.
void circle_points(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius_m, std::vector<Eigen::Vector2d>& out) {
    const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u).normalized();
    constexpr int kPoints = 32;
    for (int k = 0; k < kPoints; ++k) {
        const double a = 2.0 * M_PI * k / kPoints;
        out.push_back((center + radius_m * (std::cos(a) * u + std::sin(a) * v)).head<2>());
    }
}

/// `geometry` at `T` in the robot frame: its bounding box, and points of its outline seen from
/// above onto `outline` (a box's corners; a cylinder's or sphere's circles at 32 points). False
/// for a mesh.
bool measure(const urdf::Geometry& geometry, const Eigen::Isometry3d& T, AxisBox& box, std::vector<Eigen::Vector2d>& outline) {
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d at = T.translation();
    Eigen::Vector3d half;
    switch (geometry.type) {
        case urdf::Geometry::BOX: {
            const auto& b = static_cast<const urdf::Box&>(geometry);
            const Eigen::Vector3d h = 0.5 * Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
            half = R.cwiseAbs() * h;
            for (int corner = 0; corner < 8; ++corner) {
                const Eigen::Vector3d s((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
                outline.push_back((T * h.cwiseProduct(s)).head<2>());
            }
            break;
        }
        case urdf::Geometry::CYLINDER: {  // along its z
            const auto& c = static_cast<const urdf::Cylinder&>(geometry);
            const Eigen::Vector3d axis = R.col(2);
            for (int i = 0; i < 3; ++i) {
                half[i] = c.radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i])) + 0.5 * c.length * std::abs(axis[i]);
            }
            for (const double end : {-0.5, 0.5}) circle_points(at + end * c.length * axis, axis, c.radius, outline);
            break;
        }
        case urdf::Geometry::SPHERE: {
            const double r = static_cast<const urdf::Sphere&>(geometry).radius;
            half.setConstant(r);
            circle_points(at, Eigen::Vector3d::UnitZ(), r, outline);
            break;
        }
        case urdf::Geometry::MESH: return false;
    }
    box.min = at - half, box.max = at + half;
    return true;
}

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points) {
    std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    if (points.size() < 3) return points;
    const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<Eigen::Vector2d> hull(2 * points.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {  // the lower chain
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
        hull[k++] = points[i];
    }
    for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // the upper chain
        while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
        hull[k++] = points[i];
    }
    hull.resize(k - 1);
    return hull;
}

std::string number(double v) {
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
}

std::string xyz(const Eigen::Vector3d& v) { return number(v.x()) + ' ' + number(v.y()) + ' ' + number(v.z()); }

/// An <origin> element for `T`.
std::string origin(const Eigen::Isometry3d& T) {
    // URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
    const Eigen::Matrix3d R = T.linear();
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
    return "<origin xyz=\"" + xyz(T.translation()) + "\" rpy=\"" + xyz({roll, pitch, yaw}) + "\"/>";
}

std::string box_collision(const AxisBox& b) {
    return "    <collision><origin xyz=\"" + xyz(0.5 * (b.min + b.max)) + "\"/><geometry><box size=\"" + xyz(b.max - b.min) +
           "\"/></geometry></collision>\n";
}

/// A joint; `axis` and `limit_rad` for a moving one (continuous without a limit, else revolute).
std::string joint(const std::string& name, const std::string& parent, const std::string& child, const Eigen::Isometry3d& T,
                  const std::optional<Eigen::Vector3d>& axis = std::nullopt, double limit_rad = 0.0) {
    const std::string type = !axis ? "fixed" : limit_rad > 0 ? "revolute" : "continuous";
    std::string motion;
    if (axis) motion = "<axis xyz=\"" + xyz(*axis) + "\"/>";
    if (axis && limit_rad > 0) {
        motion += "<limit lower=\"" + number(-limit_rad) + "\" upper=\"" + number(limit_rad) + "\" effort=\"1\" velocity=\"10\"/>";
    }
    return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child + "\"/>" +
           origin(T) + motion + "</joint>\n";
}

}  // namespace

UrdfBody read_urdf_body(const std::string& urdf_xml, const std::string& base_frame) {
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
    if (!model || !model->getRoot()) throw std::invalid_argument("not a URDF the parser reads (its error is logged above)");
    std::map<std::string, Eigen::Isometry3d> T_root;
    link_poses(model->getRoot(), Eigen::Isometry3d::Identity(), T_root);
    if (!T_root.count(base_frame)) throw std::invalid_argument("no link '" + base_frame + "' (the robot's frame)");
    const Eigen::Isometry3d T_base_root = T_root.at(base_frame).inverse();
    UrdfBody body;
    body.name = model->getName();
    for (const auto& [name, T_root_link] : T_root) {
        const urdf::LinkConstSharedPtr link = model->getLink(name);
        for (const urdf::CollisionSharedPtr& c : link->collision_array) {
            if (!c || !c->geometry) continue;
            AxisBox box;
            if (measure(*c->geometry, T_base_root * T_root_link * isometry(c->origin), box, body.outline_robot)) {
                body.collisions_robot.push_back(box);
            } else if (std::find(body.mesh_links.begin(), body.mesh_links.end(), name) == body.mesh_links.end()) {
                body.mesh_links.push_back(name);
            }
        }
    }
    if (body.collisions_robot.empty()) {
        throw std::invalid_argument("no box, cylinder or sphere collision to take the body from" +
                                    std::string(body.mesh_links.empty() ? "" : " (meshes are not counted)"));
    }
    return body;
}

void apply_urdf_body(const UrdfBody& body, RobotDescription& robot) {
    std::vector<Eigen::Vector2d> hull = convex_hull(body.outline_robot);
    double radius_m = 0.0;
    for (const Eigen::Vector2d& c : hull) radius_m = std::max(radius_m, c.norm());
    if (hull.size() < 3 || radius_m < 0.1) throw std::invalid_argument("the footprint reaches less than 0.1 m from the origin");
    // The origin inside the hull: every edge turns it to the left.
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const Eigen::Vector2d a = hull[i], e = hull[(i + 1) % hull.size()] - a;
        if (e.x() * (-a).y() - e.y() * (-a).x() < 0) {
            throw std::invalid_argument("the footprint lies beside the robot's origin (the robot frame is between the wheels)");
        }
    }
    const Eigen::Vector3d scanner = robot.T_robot_scanner.translation();
    double top_m = scanner.z();
    robot.body_robot.clear();
    for (const AxisBox& b : body.collisions_robot) {
        top_m = std::max(top_m, b.max.z());
        if (!b.contains(scanner)) robot.body_robot.push_back(b);
    }
    robot.name = body.name;
    robot.footprint_polygon_m = std::move(hull);
    robot.footprint_radius_m = radius_m;
    robot.height_m = top_m;
}

std::string robot_urdf(const RobotDescription& robot, const RobotUrdfFrames& frames, const Eigen::Isometry3d& T_link_laser,
                       const Eigen::Vector3d& joint_axis, double joint_limit_rad) {
    std::string urdf = "<?xml version=\"1.0\"?>\n<robot name=\"" + robot.name + "\">\n  <link name=\"" + frames.base + "\">\n";
    for (const AxisBox& b : robot.body_robot) urdf += box_collision(b);
    // The robot's outline as it plans and collides: the footprint's circle from the floor to its top.
    urdf += "    <collision><origin xyz=\"0 0 " + number(robot.height_m / 2) +
            "\"/><geometry><cylinder radius=\"" + number(robot.footprint_radius_m) + "\" length=\"" + number(robot.height_m) +
            "\"/></geometry></collision>\n  </link>\n";
    for (const std::string* link : {&frames.rosi_base, &frames.rosi_link, &frames.laser, &frames.camera}) {
        urdf += "  <link name=\"" + *link + "\"/>\n";
    }
    urdf += joint(frames.rosi_base + "_mount", frames.base, frames.rosi_base, robot.T_robot_scanner);
    urdf += joint(frames.rosi_joint, frames.rosi_base, frames.rosi_link, Eigen::Isometry3d::Identity(), joint_axis, joint_limit_rad);
    urdf += joint(frames.laser + "_mount", frames.rosi_link, frames.laser, T_link_laser);
    urdf += joint(frames.camera + "_mount", frames.rosi_base, frames.camera, robot.T_scanner_camera);
    return urdf + "</robot>\n";
}

}  // namespace nbv::drivers
