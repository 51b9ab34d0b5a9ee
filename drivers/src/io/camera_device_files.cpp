#include "nbv/drivers/io/camera_device_files.hpp"

#include "parse_support.hpp"
#include "yaml_section.hpp"
#include "yaml_subset.hpp"

namespace nbv::drivers {

std::optional<RobotCameraDevice> read_robot_camera_device(const std::filesystem::path& robot_file) {
    const json doc = parse_yaml_subset(parse::read_all(robot_file), robot_file);
    if (!doc.is_object() || !doc.contains("camera_device")) return std::nullopt;
    Section top(doc, "", robot_file);
    Section s(top.node("camera_device"), "camera_device", robot_file);
    RobotCameraDevice out;
    out.source = s.text("source", "");
    if (out.source.empty()) throw s.error("source", "is needed (/dev/video0, its number, or a sequence frames/%04d.png)");
    const std::string intrinsics = s.text("intrinsics_file", "");
    if (intrinsics.empty()) throw s.error("intrinsics_file", "is needed (station calibrate-intrinsics writes it)");
    s.finish();
    out.intrinsics_file = intrinsics;
    if (out.intrinsics_file.is_relative()) out.intrinsics_file = robot_file.parent_path() / out.intrinsics_file;
    // A sequence's pattern is relative to the robot file too; a device's path or number is not.
    if (out.source.find('%') != std::string::npos && std::filesystem::path(out.source).is_relative()) {
        out.source = (robot_file.parent_path() / out.source).string();
    }
    out.intrinsics = read_camera_intrinsics(out.intrinsics_file);
    return out;
}

}  // namespace nbv::drivers
