#include "nbv/drivers/io/rosi_files.hpp"

#include <cmath>
#include <cstdio>

#include "parse_support.hpp"
#include "yaml_section.hpp"
#include "yaml_subset.hpp"

namespace nbv::drivers {
namespace {

constexpr const char* kCalibrationKey = "is not a RoSi calibration key (docs/ACQUISITION.md)";

RosiMount mount_from(const json& doc, const std::filesystem::path& path) {
    Section s(doc, "", path, kCalibrationKey);
    RosiMount m;
    m.alpha_zero_rad = deg_to_rad(s.number("alpha_zero_deg", 0.0, -10.0, 10.0));
    m.tilt_rad = deg_to_rad(s.number("tilt_deg", 0.0, -10.0, 10.0));
    const auto o = s.numbers("offset_m", 3, {0.0, 0.0, 0.0}, -0.5, 0.5);
    m.offset_x_m = o[0], m.offset_y_m = o[1], m.offset_z_m = o[2];
    m.beta_zero_rad = deg_to_rad(s.number("beta_zero_deg", 0.0, -180.0, 180.0));
    s.number("rms_before_m", 0.0, 0.0, 10.0);  // the figures it was made with: kept, not used
    s.number("rms_after_m", 0.0, 0.0, 10.0);
    s.number("planes", 0.0, 0.0, 100.0);
    s.finish();
    return m;
}

Lms200Config lms_from(Section& rosi, const std::filesystem::path& path) {
    Lms200Config c;
    if (!rosi.has("lms")) throw rosi.error("lms", "is needed: the LMS200's port");
    Section s(rosi.node("lms"), "rosi.lms", path);
    c.port = s.text("port", "");
    if (c.port.empty()) throw s.error("port", "is needed (the LMS200's serial line, /dev/ttyUSB0)");
    c.baud = static_cast<int>(s.number("baud", c.baud, 9600, 500000));
    if (!lms::baud_mode(c.baud)) throw s.error("baud", "must be 9600, 19200, 38400 or 500000");
    c.angle_deg = static_cast<int>(s.number("angle_deg", c.angle_deg, 100, 180));
    c.resolution_cdeg = static_cast<int>(std::lround(100 * s.number("resolution_deg", c.resolution_cdeg / 100.0, 0.25, 1.0)));
    if (!lms::valid_variant(c.angle_deg, c.resolution_cdeg)) {
        throw s.error("resolution_deg", "with angle_deg: 100 or 180 deg at 0.5 or 1 deg, or 100 deg at 0.25 deg");
    }
    c.answer_timeout_s = s.number("answer_timeout_s", c.answer_timeout_s, 0.05, 10.0);
    c.reflectivity = s.boolean("reflectivity", c.reflectivity);
    s.finish();
    return c;
}

RotationUnitConfig unit_from(Section& rosi, const std::filesystem::path& path) {
    RotationUnitConfig c;
    if (!rosi.has("unit")) throw rosi.error("unit", "is needed: the rotation unit's port");
    Section s(rosi.node("unit"), "rosi.unit", path);
    c.port = s.text("port", "");
    if (c.port.empty()) throw s.error("port", "is needed (the rotation unit's serial line)");
    c.baud = static_cast<int>(s.number("baud", c.baud, 9600, 500000));
    if (!SerialPort::supported_baud(c.baud)) throw s.error("baud", "must be 9600, 19200, 38400, 57600, 115200, 230400 or 500000");
    const std::string kind = s.text("kind", "encoder");
    if (kind != "encoder" && kind != "index") throw s.error("kind", "must be encoder (\"A <ticks> <micros>\") or index (\"I <micros>\")");
    c.kind = kind == "encoder" ? RotationUnitConfig::Kind::Encoder : RotationUnitConfig::Kind::Index;
    c.ticks_per_turn = static_cast<std::uint32_t>(s.number("ticks_per_turn", c.ticks_per_turn, 4, 1 << 30));
    s.finish();
    return c;
}

}  // namespace

RobotRosi parse_robot_rosi(const std::string& text, const std::filesystem::path& robot_file) {
    const json doc = parse_yaml_subset(text, robot_file);
    Section top(doc, "", robot_file);
    RobotRosi out;
    Section rosi(top.node("rosi"), "rosi", robot_file);
    out.scanner.lms = lms_from(rosi, robot_file);
    out.scanner.unit = unit_from(rosi, robot_file);
    const double step_deg = rosi.number("beta_step_deg", 1.0, 0.1, 22.5);
    const double rows = 180.0 / step_deg;
    if (std::abs(rows - std::round(rows)) > 1e-6) throw rosi.error("beta_step_deg", "must divide 180");
    out.scanner.beta_step_rad = deg_to_rad(step_deg);
    out.scanner.mirror_hz = rosi.number("mirror_hz", out.scanner.mirror_hz, 1.0, 1000.0);
    out.scanner.line_latency_s = rosi.number("line_latency_s", 0.0, 0.0, 1.0);
    out.scanner.image_timeout_s = rosi.number("image_timeout_s", out.scanner.image_timeout_s, 1.0, 600.0);
    const std::string calibration = rosi.text("calibration_file", "");
    rosi.finish();
    if (!calibration.empty()) {
        std::filesystem::path p = calibration;
        if (p.is_relative()) p = robot_file.parent_path() / p;
        out.calibration_file = p;
        std::error_code ec;
        if (std::filesystem::exists(p, ec)) {
            out.scanner.mount = read_rosi_calibration(p);
            out.calibrated = true;
        }
    }
    return out;
}

std::optional<RobotRosi> read_robot_rosi(const std::filesystem::path& robot_file) {
    const std::string text = parse::read_all(robot_file);
    const json doc = parse_yaml_subset(text, robot_file);
    if (!doc.is_object() || !doc.contains("rosi")) return std::nullopt;
    return parse_robot_rosi(text, robot_file);
}

RosiMount read_rosi_calibration(const std::filesystem::path& path) {
    return mount_from(parse_yaml_subset(parse::read_all(path), path), path);
}

std::string rosi_calibration_text(const RosiCalibration& c) {
    char b[640];
    const RosiMount& m = c.mount;
    std::snprintf(b, sizeof(b),
                  "# The RoSi's mount on its rotation unit (station calibrate-rosi, docs/ACQUISITION.md):\n"
                  "# from a full turn of %d planes, %d points; their RMS %.2f mm before, %.2f mm after.\n"
                  "alpha_zero_deg: %.5f\ntilt_deg: %.5f\noffset_m: [%.5f, %.5f, %.5f]\nbeta_zero_deg: %.5f\n"
                  "rms_before_m: %.6f\nrms_after_m: %.6f\nplanes: %d\n",
                  c.planes, c.points, 1000 * c.rms_before_m, 1000 * c.rms_after_m, rad_to_deg(m.alpha_zero_rad),
                  rad_to_deg(m.tilt_rad), m.offset_x_m, m.offset_y_m, m.offset_z_m, rad_to_deg(m.beta_zero_rad),
                  c.rms_before_m, c.rms_after_m, c.planes);
    return b;
}

}  // namespace nbv::drivers
