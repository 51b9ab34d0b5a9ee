#include "web/command_bodies.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace nbv::station {
using nlohmann::json;
namespace {

// A number from a JSON body, checked: present, finite, within [lo, hi].
double number_field(const json& body, const char* name, double lo, double hi, const char* unit) {
    if (!body.contains(name)) throw std::invalid_argument(std::string("missing \"") + name + "\"");
    const json& v = body.at(name);
    if (!v.is_number()) throw std::invalid_argument(std::string("\"") + name + "\" must be a number (" + unit + ")");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) {
        std::ostringstream out;
        out << "\"" << name << "\" = " << x << " is out of range [" << lo << ", " << hi << "] " << unit;
        throw std::invalid_argument(out.str());
    }
    return x;
}

}  // namespace

json parse_command_json(const std::string& content_type, const std::string& body) {
    if (content_type.rfind("application/json", 0) != 0) {
        throw std::invalid_argument("the body must be JSON (Content-Type: application/json), not '" + content_type + "'");
    }
    json parsed;
    try {
        parsed = json::parse(body);
    } catch (const json::exception& e) {  // a syntax error, bytes that are no UTF-8, a number beyond double's range
        throw std::invalid_argument(std::string("malformed JSON: ") + e.what());
    }
    if (!parsed.is_object()) throw std::invalid_argument("the body must be a JSON object");
    return parsed;
}

OverrideBody parse_override_body(const std::string& content_type, const std::string& body) {
    const json j = parse_command_json(content_type, body);
    return {number_field(j, "x", -1e4, 1e4, "m"), number_field(j, "y", -1e4, 1e4, "m"),
            number_field(j, "yaw", -360, 360, "deg")};
}

DoorBody parse_door_body(const std::string& content_type, const std::string& body) {
    const json j = parse_command_json(content_type, body);
    if (!j.contains("id") || !j.at("id").is_number_integer()) throw std::invalid_argument("\"id\" must be a door's number");
    if (!j.contains("approve") || !j.at("approve").is_boolean()) throw std::invalid_argument("\"approve\" must be true or false");
    if (j.at("id").is_number_unsigned() && j.at("id").get<std::uint64_t>() > static_cast<std::uint64_t>(INT32_MAX)) {
        throw std::invalid_argument("there is no door " + j.at("id").dump());
    }
    return {j.at("id").get<long long>(), j.at("approve").get<bool>()};
}

}  // namespace nbv::station
