#include "web/web_server.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "nbv/engine/math/angles.hpp"

namespace nbv::station {
using nlohmann::json;
namespace {

void answer_json(httplib::Response& res, int status, const json& body) {
    res.status = status;
    res.set_header("Cache-Control", "no-store");
    res.set_content(body.dump() + "\n", "application/json");
}

void answer_error(httplib::Response& res, int status, const std::string& message) {
    answer_json(res, status, {{"ok", false}, {"error", message}});
}

void answer_action(httplib::Response& res, const ActionResult& r) {
    if (r.ok()) {
        answer_json(res, 200, {{"ok", true}, {"outcome", r.message}});
    } else {
        answer_error(res, r.status, r.message);
    }
}

bool equal_in_constant_time(const std::string& a, const std::string& b) {
    if (a.size() != b.size()) return false;
    unsigned char diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
    return diff == 0;
}

// The token a request carries: "Authorization: Bearer T" or the cookie nbv_token=T.
std::optional<std::string> carried_token(const httplib::Request& req) {
    const std::string auth = req.get_header_value("Authorization");
    if (auth.rfind("Bearer ", 0) == 0) return auth.substr(7);
    const std::string cookies = req.get_header_value("Cookie");
    for (std::size_t from = 0; from < cookies.size();) {
        std::size_t end = cookies.find(';', from);
        if (end == std::string::npos) end = cookies.size();
        std::string item = cookies.substr(from, end - from);
        item.erase(0, item.find_first_not_of(' '));
        if (item.rfind("nbv_token=", 0) == 0) return item.substr(10);
        from = end + 1;
    }
    return std::nullopt;
}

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

json parse_body(const httplib::Request& req) {
    const std::string type = req.get_header_value("Content-Type");
    if (type.rfind("application/json", 0) != 0) {
        throw std::invalid_argument("the body must be JSON (Content-Type: application/json), not '" + type + "'");
    }
    json body;
    try {
        body = json::parse(req.body);
    } catch (const json::parse_error& e) {
        throw std::invalid_argument(std::string("malformed JSON: ") + e.what());
    }
    if (!body.is_object()) throw std::invalid_argument("the body must be a JSON object");
    return body;
}

// The 3D view's query: ?yaw=DEG&pitch=DEG&zoom=F&w=PX&h=PX, each checked.
LiveCamera camera_from_query(const httplib::Request& req) {
    const auto param = [&](const char* name, double fallback, double lo, double hi) {
        if (!req.has_param(name)) return fallback;
        const std::string text = req.get_param_value(name);
        std::size_t used = 0;
        double v = 0;
        try {
            v = std::stod(text, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != text.size() || !std::isfinite(v) || v < lo || v > hi) {
            std::ostringstream out;
            out << "query '" << name << "=" << text << "': expected a number in [" << lo << ", " << hi << "]";
            throw std::invalid_argument(out.str());
        }
        return v;
    };
    LiveCamera c;
    c.yaw_deg = static_cast<int>(std::lround(param("yaw", 0, -3600, 3600))) % 360;
    c.pitch_deg = static_cast<int>(std::lround(param("pitch", 0, -80, 80)));
    c.zoom_percent = static_cast<int>(std::lround(100.0 * param("zoom", 1.0, 0.05, 20.0)));
    c.width_px = static_cast<int>(param("w", 960, 64, 1920));
    c.height_px = static_cast<int>(param("h", 540, 64, 1080));
    return c;
}

std::string regex_escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (std::string_view("\\^$.|?*+()[]{}").find(c) != std::string_view::npos) out += '\\';
        out += c;
    }
    return out;
}

const char* content_type_of(const std::filesystem::path& file) {
    static const std::map<std::string, const char*> types = {
        {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},   {".png", "image/png"},
        {".svg", "image/svg+xml"},             {".ico", "image/x-icon"}};
    const auto it = types.find(file.extension().string());
    return it == types.end() ? nullptr : it->second;
}

}  // namespace

void parse_web_address(const std::string& text, WebServerOptions& options) {
    const std::size_t colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0) {
        throw std::invalid_argument("'" + text + "': expected HOST:PORT, e.g. 127.0.0.1:8080");
    }
    const std::string port = text.substr(colon + 1);
    std::size_t used = 0;
    int p = -1;
    try {
        p = std::stoi(port, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (port.empty() || used != port.size() || p < 0 || p > 65535) {
        throw std::invalid_argument("'" + text + "': the port must be a number from 0 to 65535");
    }
    options.host = text.substr(0, colon);
    options.port = p;
}

std::string make_operator_token() {
    std::random_device random;
    std::ostringstream out;
    for (int k = 0; k < 4; ++k) {
        char part[9];
        std::snprintf(part, sizeof part, "%08x", static_cast<unsigned>(random()));
        out << part;
    }
    return out.str();
}

WebServer::WebServer(StationBackend& backend, LiveViews& views, WebServerOptions options)
    : backend_(backend), views_(views), options_(std::move(options)), server_(std::make_unique<httplib::Server>()) {
    if (options_.token.empty()) options_.token = make_operator_token();
    if (!std::filesystem::exists(options_.static_dir / "index.html")) {
        throw std::runtime_error("the web page is missing: no index.html in '" + options_.static_dir.string() + "'");
    }
    const int threads = options_.threads;
    server_->new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
    // SO_REUSEADDR (a restart binds at once) but not httplib's default SO_REUSEPORT, with which a
    // second station would share the port with the first and get half its requests.
    server_->set_socket_options([](int sock) {
        int yes = 1;
        setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    server_->set_payload_max_length(options_.max_body_bytes);
    server_->set_keep_alive_max_count(100);
    add_routes();
    if (options_.port == 0) {
        port_ = server_->bind_to_any_port(options_.host);
        if (port_ < 0) port_ = 0;
    } else if (server_->bind_to_port(options_.host, options_.port)) {
        port_ = options_.port;
    }
    if (port_ <= 0) {
        throw std::runtime_error("cannot serve on " + options_.host + ":" + std::to_string(options_.port) +
                                 " (the address is in use or not this machine's)");
    }
    if (options_.host != "127.0.0.1" && options_.host != "localhost" && options_.host != "::1") {
        spdlog::warn("the web station listens on {} beyond this machine: anyone who can reach it can watch", options_.host);
    }
    listener_ = std::thread([this] { server_->listen_after_bind(); });
}

WebServer::~WebServer() { stop(); }

std::string WebServer::url() const { return "http://" + options_.host + ":" + std::to_string(port_) + "/"; }

void WebServer::stop() {
    if (stopping_.exchange(true)) return;
    server_->stop();
    if (listener_.joinable()) listener_.join();
}

void WebServer::add_routes() {
    httplib::Server& s = *server_;
    s.set_logger([](const httplib::Request& req, const httplib::Response& res) {
        spdlog::debug("web: {} {} -> {}", req.method, req.path, res.status);
    });
    s.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown error";
        try {
            std::rethrow_exception(ep);
        } catch (const std::exception& e) {
            what = e.what();
        } catch (...) {
        }
        spdlog::error("web: {} {} failed: {}", req.method, req.path, what);
        answer_error(res, 500, what);
    });
    s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return;
        const std::string what = res.status == 404   ? "no such page or API: " + req.path
                                 : res.status == 413 ? "the request body is too large"
                                 : res.status == 405 ? "method not allowed"
                                 : req.method == "POST" && !req.has_header("Content-Length")
                                     ? "a POST needs a Content-Length (an empty body for commands without one: curl -d '')"
                                     : "bad request";
        answer_error(res, res.status, what);
    });

    // The page's files: exactly those in the static folder at start (no path leaves it).
    std::map<std::string, std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(options_.static_dir)) {
        if (entry.is_regular_file() && content_type_of(entry.path())) files["/" + entry.path().filename().string()] = entry.path();
    }
    files["/"] = options_.static_dir / "index.html";
    for (const auto& [route, file] : files) {
        const std::filesystem::path path = file;
        s.Get(regex_escaped(route), [path](const httplib::Request&, httplib::Response& res) {
            std::ifstream in(path, std::ios::binary);
            if (!in) return answer_error(res, 404, "the page's file " + path.filename().string() + " is gone");
            std::ostringstream bytes;
            bytes << in.rdbuf();
            res.set_header("Cache-Control", "no-cache");
            res.set_content(bytes.str(), content_type_of(path));
        });
    }

    const auto authorized = [this](const httplib::Request& req, httplib::Response& res) {
        const std::optional<std::string> token = carried_token(req);
        if (!token) {
            answer_error(res, 401, "commands need the operator token (Authorization: Bearer TOKEN, printed at start)");
            return false;
        }
        if (!equal_in_constant_time(*token, options_.token)) {
            answer_error(res, 403, "wrong operator token");
            return false;
        }
        return true;
    };

    s.Get("/api/state", [this, authorized](const httplib::Request& req, httplib::Response& res) {
        json state = backend_.state();
        const std::optional<std::string> token = carried_token(req);
        state["operator"] = token && equal_in_constant_time(*token, options_.token);
        state["commandable"] = backend_.commandable();
        answer_json(res, 200, state);
    });
    s.Get("/api/grid.png", [this](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-store");
        res.set_content(views_.grid_png(), "image/png");
    });
    s.Get("/api/ratings.png", [this](const httplib::Request&, httplib::Response& res) {
        double best = 0;
        const std::string png = views_.ratings_png(&best);
        res.set_header("Cache-Control", "no-store");
        res.set_header("X-Best-Rating", std::to_string(best));
        res.set_content(png, "image/png");
    });
    // The view's camera from the query and its first frame; null after answering why not.
    const auto first_frame = [this](const httplib::Request& req, httplib::Response& res, LiveCamera& camera)
        -> std::shared_ptr<const LiveFrame> {
        try {
            camera = camera_from_query(req);
        } catch (const std::invalid_argument& e) {
            answer_error(res, 400, e.what());
            return nullptr;
        }
        auto frame = views_.frame(camera, 0, std::chrono::seconds(20));
        if (!frame || frame->jpeg.empty()) {
            answer_error(res, 503, frame ? "no 3D view: " + frame->error : "the 3D view is not ready yet");
            return nullptr;
        }
        return frame;
    };
    s.Get("/api/view.jpg", [first_frame](const httplib::Request& req, httplib::Response& res) {
        LiveCamera camera;
        const auto frame = first_frame(req, res, camera);
        if (!frame) return;
        res.set_header("Cache-Control", "no-store");
        res.set_content(frame->jpeg, "image/jpeg");
    });
    s.Get("/stream.mjpg", [this, first_frame](const httplib::Request& req, httplib::Response& res) {
        LiveCamera camera;
        const auto first = first_frame(req, res, camera);
        if (!first) return;
        res.set_header("Cache-Control", "no-store");
        res.set_content_provider("multipart/x-mixed-replace; boundary=nbvframe",
                                 [this, camera, frame = first](std::size_t, httplib::DataSink& sink) mutable {
            auto last_sent = std::chrono::steady_clock::time_point{};
            std::uint64_t sent = 0;
            // Each part ends with the next boundary: a browser shows a part when it sees the
            // boundary after it, so the frame shows now, not when the next one comes.
            if (!sink.write("--nbvframe\r\n", 12)) return false;
            while (!stopping_ && sink.is_writable()) {
                // A frame when the view changes, and the last one again every few seconds (a
                // late-joining proxy or a browser that dropped one still shows the view).
                const auto now = std::chrono::steady_clock::now();
                if (frame && !frame->jpeg.empty() && (frame->version != sent || now - last_sent > std::chrono::seconds(3))) {
                    const std::string head = "Content-Type: image/jpeg\r\nContent-Length: " +
                                             std::to_string(frame->jpeg.size()) + "\r\n\r\n";
                    if (!sink.write(head.data(), head.size()) || !sink.write(frame->jpeg.data(), frame->jpeg.size()) ||
                        !sink.write("\r\n--nbvframe\r\n", 14)) {
                        return false;
                    }
                    sent = frame->version, last_sent = now;
                }
                frame = views_.frame(camera, sent, std::chrono::seconds(1));
            }
            return false;
        });
    });
    s.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-store");
        res.set_header("X-Accel-Buffering", "no");
        res.set_chunked_content_provider("text/event-stream", [this](std::size_t, httplib::DataSink& sink) {
            std::uint64_t seen = 0;
            auto last_write = std::chrono::steady_clock::now();
            const std::string hello = "retry: 2000\n\n";
            if (!sink.write(hello.data(), hello.size())) return false;
            while (!stopping_ && sink.is_writable()) {
                const auto begin = std::chrono::steady_clock::now();
                const std::uint64_t now_version = backend_.wait_for_change(seen, std::chrono::seconds(1));
                if (stopping_) break;
                if (now_version != seen) {
                    seen = now_version;
                    json state = backend_.state();
                    state["commandable"] = backend_.commandable();
                    const std::string event = "event: state\ndata: " + state.dump() + "\n\n";
                    if (!sink.write(event.data(), event.size())) return false;
                    last_write = std::chrono::steady_clock::now();
                } else if (std::chrono::steady_clock::now() - last_write > std::chrono::seconds(15)) {
                    if (!sink.write(": alive\n\n", 10)) return false;
                    last_write = std::chrono::steady_clock::now();
                } else if (std::chrono::steady_clock::now() - begin < std::chrono::milliseconds(50)) {
                    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the backend is down
                }
            }
            sink.done();
            return false;
        });
    });

    // Commands.
    const auto command = [this, authorized, &s](const std::string& path, std::function<ActionResult(const httplib::Request&)> act) {
        s.Post(path, [this, authorized, act, path](const httplib::Request& req, httplib::Response& res) {
            if (!authorized(req, res)) return;
            if (!backend_.commandable()) return answer_action(res, backend_.approve());
            ActionResult r;
            try {
                r = act(req);
            } catch (const std::invalid_argument& e) {
                return answer_error(res, 400, e.what());
            }
            spdlog::info("operator: {} -> {} {}", path, r.status, r.message);
            answer_action(res, r);
        });
    };
    command("/api/approve", [this](const httplib::Request&) { return backend_.approve(); });
    command("/api/pause", [this](const httplib::Request&) { return backend_.pause(); });
    command("/api/resume", [this](const httplib::Request&) { return backend_.resume(); });
    command("/api/stop", [this](const httplib::Request&) { return backend_.stop(); });
    command("/api/override", [this](const httplib::Request& req) {
        const json body = parse_body(req);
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
    command("/api/door", [this](const httplib::Request& req) {
        const json body = parse_body(req);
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
