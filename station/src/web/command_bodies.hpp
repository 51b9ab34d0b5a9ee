#pragma once
// The bodies of the operator's commands, as pure functions of the Content-Type and the bytes
// (no server): JSON objects with checked fields. Each throws std::invalid_argument naming what
// is wrong, which the server answers 400 (web_commands.cpp); tests/fuzz feeds them any bytes.
#include <nlohmann/json.hpp>
#include <string>

namespace nbv::station {

/// POST /api/override {"x": m, "y": m, "yaw": deg}: finite, |x|, |y| <= 1e4 m, |yaw| <= 360 deg.
struct OverrideBody {
    double x_m = 0, y_m = 0, yaw_deg = 0;
};
/// POST /api/door {"id": n, "approve": true|false}.
struct DoorBody {
    long long id = 0;
    bool approve = false;
};

/// The body as a JSON object (Content-Type application/json); a syntax error, bytes that are no
/// UTF-8 or a number beyond a double's range is "malformed JSON: ..." with the parser's message.
nlohmann::json parse_command_json(const std::string& content_type, const std::string& body);
OverrideBody parse_override_body(const std::string& content_type, const std::string& body);
DoorBody parse_door_body(const std::string& content_type, const std::string& body);

}  // namespace nbv::station
