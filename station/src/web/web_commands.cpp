// The operator's commands: POST /api/approve, pause, resume, stop, override and door. The
// pre-routing handler (web_server.cpp) has checked the host, the origin, the token and that a
// length is given before any of this runs.
#include <cmath>
#include <sstream>

#include <spdlog/spdlog.h>

#include "nbv/engine/math/angles.hpp"
#include "web/web_server.hpp"
#include "web/http_answers.hpp"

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

json parse_body(const httplib::Request& req, const std::string& text) {
    const std::string type = req.get_header_value("Content-Type");
    if (type.rfind("application/json", 0) != 0) {
        throw std::invalid_argument("the body must be JSON (Content-Type: application/json), not '" + type + "'");
    }
    json body;
    try {
        body = json::parse(text);
    } catch (const json::exception& e) {  // a syntax error, bytes that are no UTF-8, a number beyond double's range
        throw std::invalid_argument(std::string("malformed JSON: ") + e.what());
    }
    if (!body.is_object()) throw std::invalid_argument("the body must be a JSON object");
    return body;
}

}  // namespace

void WebServer::add_commands() {
    // The pre-routing handler has checked the origin, the token and that a length is given.
    // The body is read here, capped at max_body_bytes also when it comes in chunks.
    const auto command = [this](const std::string& path, std::function<ActionResult(const httplib::Request&, const std::string&)> act) {
        server_->Post(path, [this, act, path](const httplib::Request& req, httplib::Response& res,
                                               const httplib::ContentReader& content) {
            std::string body;
            bool too_large = false;
            const bool read = content([&](const char* data, std::size_t n) {
                if (body.size() + n > options_.max_body_bytes) return !(too_large = true);
                body.append(data, n);
                return true;
            });
            if (too_large || (!read && res.status == 413)) {
                return answer_error(res, 413, "the request body is too large (at most " +
                                                  std::to_string(options_.max_body_bytes) + " bytes)");
            }
            if (!read) return answer_error(res, 400, "the request body could not be read");
            if (!backend_.commandable()) return answer_action(res, backend_.approve());
            ActionResult r;
            try {
                r = act(req, body);
            } catch (const std::invalid_argument& e) {
                return answer_error(res, 400, e.what());
            }
            spdlog::info("operator: {} -> {} {}", path, r.status, r.message);
            answer_action(res, r);
        });
    };
    command("/api/approve", [this](const httplib::Request&, const std::string&) { return backend_.approve(); });
    command("/api/pause", [this](const httplib::Request&, const std::string&) { return backend_.pause(); });
    command("/api/resume", [this](const httplib::Request&, const std::string&) { return backend_.resume(); });
    command("/api/stop", [this](const httplib::Request&, const std::string&) { return backend_.stop(); });
    command("/api/override", [this](const httplib::Request& req, const std::string& text) {
        const json body = parse_body(req, text);
        const double x = number_field(body, "x", -1e4, 1e4, "m");
        const double y = number_field(body, "y", -1e4, 1e4, "m");
        const double yaw = number_field(body, "yaw", -360, 360, "deg");
        const AttributedGrid& grid = backend_.snapshot()->grid;
        const Eigen::Vector2d lo = grid.origin(), hi = lo + grid.config().cell_m * Eigen::Vector2d(grid.cols(), grid.rows());
        if (x < lo.x() || y < lo.y() || x >= hi.x() || y >= hi.y()) {
            std::ostringstream out;
            out << "(" << x << ", " << y << ") is outside the grid (x " << lo.x() << " to " << hi.x() << ", y " << lo.y()
                << " to " << hi.y() << " m)";
            throw std::invalid_argument(out.str());
        }
        return backend_.override_view({x, y, deg_to_rad(yaw)});
    });
    command("/api/door", [this](const httplib::Request& req, const std::string& text) {
        const json body = parse_body(req, text);
        if (!body.contains("id") || !body.at("id").is_number_integer()) throw std::invalid_argument("\"id\" must be a door's number");
        if (!body.contains("approve") || !body.at("approve").is_boolean()) throw std::invalid_argument("\"approve\" must be true or false");
        const long long id = body.at("id").get<long long>();
        const std::size_t doors = backend_.snapshot()->doors.size();
        if (id < 0 || static_cast<std::size_t>(id) >= doors) {
            throw std::invalid_argument("there is no door " + std::to_string(id) + " (" + std::to_string(doors) + " known)");
        }
        return backend_.decide_door(static_cast<int>(id), body.at("approve").get<bool>());
    });
}

}  // namespace nbv::station
