#pragma once
// The web station's answers, shared by its routes (web_server.cpp) and commands
// (web_commands.cpp): JSON with an error message or an action's outcome, never cached. Include
// after Eigen (httplib brings <resolv.h>, whose macro _res clashes with Eigen's names).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "web/request_checks.hpp"
#include "web/station_backend.hpp"

#include <httplib.h>

namespace nbv::station {

inline void answer_json(httplib::Response& res, int status, const nlohmann::json& body) {
    res.status = status;
    res.set_header("Cache-Control", "no-store");
    // Messages may quote what a client sent: bytes that are no UTF-8 become U+FFFD.
    res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", "application/json");
}

inline void answer_error(httplib::Response& res, int status, const std::string& message) {
    answer_json(res, status, {{"ok", false}, {"error", message}});
}

inline void answer_action(httplib::Response& res, const ActionResult& r) {
    if (r.ok()) {
        answer_json(res, 200, {{"ok", true}, {"outcome", r.message}});
    } else {
        answer_error(res, r.status, r.message);
    }
}

// The token the request carries, by header or cookie.
inline std::optional<std::string> carried_token(const httplib::Request& req) {
    return station::carried_token(req.get_header_value("Authorization"), req.get_header_value("Cookie"));
}

}  // namespace nbv::station
