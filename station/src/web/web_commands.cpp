// The operator's commands: POST /api/approve, pause, resume, stop, override and door. The
// pre-routing handler (web_server.cpp) has checked the host, the origin, the token and that a
// length is given before any of this runs.
#include <sstream>

#include <spdlog/spdlog.h>

#include "nbv/engine/math/angles.hpp"
#include "web/command_bodies.hpp"
#include "web/http_answers.hpp"
#include "web/web_server.hpp"

namespace nbv::station {
using nlohmann::json;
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
        const auto [x, y, yaw] = parse_override_body(req.get_header_value("Content-Type"), text);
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
        const DoorBody body = parse_door_body(req.get_header_value("Content-Type"), text);
        const std::size_t doors = backend_.snapshot()->doors.size();
        if (body.id < 0 || static_cast<std::size_t>(body.id) >= doors) {
            throw std::invalid_argument("there is no door " + std::to_string(body.id) + " (" + std::to_string(doors) + " known)");
        }
        return backend_.decide_door(static_cast<int>(body.id), body.approve);
    });
}

}  // namespace nbv::station
