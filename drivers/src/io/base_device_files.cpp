#include "nbv/drivers/io/base_device_files.hpp"

#include "nbv/drivers/lms/serial_port.hpp"
#include "parse_support.hpp"
#include "yaml_section.hpp"
#include "yaml_subset.hpp"

namespace nbv::drivers {

std::optional<RobotBaseDevice> read_robot_base_device(const std::filesystem::path& robot_file) {
    const json doc = parse_yaml_subset(parse::read_all(robot_file), robot_file);
    if (!doc.is_object() || !doc.contains("base_device")) return std::nullopt;
    Section top(doc, "", robot_file);
    Section s(top.node("base_device"), "base_device", robot_file);
    RobotBaseDevice out;
    out.port = s.text("port", "");
    if (out.port.empty()) throw s.error("port", "is needed (the base's serial line, e.g. /dev/ttyUSB0)");
    out.baud = static_cast<int>(s.number("baud", out.baud, 9600, 500000));
    if (!SerialPort::supported_baud(out.baud)) {
        throw s.error("baud", "must be 9600, 19200, 38400, 57600, 115200, 230400 or 500000");
    }
    out.answer_margin_s = s.number("answer_margin_s", out.answer_margin_s, 0.1, 60.0);
    s.finish();
    return out;
}

LineBaseConfig line_base_config(const RobotBaseDevice& device, const RobotDescription& robot, const Pose2& start) {
    LineBaseConfig c;
    c.port = device.port;
    c.baud = device.baud;
    c.start = start;
    c.max_speed_mps = robot.max_speed_mps;
    c.max_turn_rate_rad_s = robot.max_turn_rate_rad_s;
    c.answer_margin_s = device.answer_margin_s;
    return c;
}

}  // namespace nbv::drivers
