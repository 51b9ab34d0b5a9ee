#include "web/web_server.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "nbv/engine/math/angles.hpp"
#include "web/http_answers.hpp"
#include "web/request_checks.hpp"

namespace nbv::station {
using nlohmann::json;
namespace {

// The 3D view's query: ?yaw=DEG&pitch=DEG&zoom=F&panx=M&pany=M&w=PX&h=PX, each checked.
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
    c.pan_right_cm = static_cast<int>(std::lround(100.0 * param("panx", 0.0, -200.0, 200.0)));
    c.pan_up_cm = static_cast<int>(std::lround(100.0 * param("pany", 0.0, -200.0, 200.0)));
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
    const int watching = options_.threads - options_.operator_connections;
    if (options_.operator_connections < 1 || options_.max_streams < 1 || options_.max_streams >= watching) {
        throw std::invalid_argument(
            "the web station needs operator_connections >= 1 and 1 <= max_streams < threads - operator_connections");
    }
    const int threads = options_.threads;
    server_->new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
    // SO_REUSEADDR (a restart binds at once) but not httplib's default SO_REUSEPORT.
    server_->set_socket_options([](int sock) {
        int yes = 1;
        setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    server_->set_payload_max_length(options_.max_body_bytes);
    add_routes();
    // The HTTP server on loopback, behind the front door on the public address.
    const int server_port = server_port_ = server_->bind_to_any_port("127.0.0.1");
    if (server_port <= 0) throw std::runtime_error("the web station's server cannot bind a loopback port");
    FrontDoorOptions door;
    door.host = options_.host, door.port = options_.port, door.server_port = server_port, door.token = options_.token;
    door.max_watching = watching, door.max_operator = options_.operator_connections;
    door.max_head_bytes = options_.max_head_bytes;
    front_ = std::make_unique<FrontDoor>(door);  // throws naming the address when it cannot be bound
    port_ = front_->port();
    names_.emplace(options_.host, port_, options_.host_names);
    if (options_.host != "127.0.0.1" && options_.host != "localhost" && options_.host != "::1") {
        spdlog::warn("the web station listens on {} beyond this machine: anyone who can reach it can watch", options_.host);
    }
    listener_ = std::thread([this] { server_->listen_after_bind(); });
}

WebServer::~WebServer() { stop(); }

std::string WebServer::url() const { return "http://" + options_.host + ":" + std::to_string(port_) + "/"; }

void WebServer::stop() {
    if (stopping_.exchange(true)) return;
    if (front_) front_->stop();
    server_->stop();
    if (listener_.joinable()) listener_.join();
}

std::shared_ptr<void> WebServer::take_stream_slot() {
    if (streams_.fetch_add(1) >= options_.max_streams) {
        --streams_;
        return nullptr;
    }
    return std::shared_ptr<void>(static_cast<void*>(this), [this](void*) { --streams_; });  // nothing deleted
}

void WebServer::add_routes() {
    add_checks();
    add_views();
    add_commands();
}

bool WebServer::operator_token(const httplib::Request& req) const {
    const std::optional<std::string> token = carried_token(req);
    return token && equal_in_constant_time(*token, options_.token);
}

void WebServer::add_checks() {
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
                                                     : "bad request";
        answer_error(res, res.status, what);
    });

    // Before a route is chosen and before any body is read: the host name, and for commands
    // their origin, the token and a length.
    s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
        using Outcome = httplib::Server::HandlerResponse;
        const std::string host = req.get_header_value("Host");
        if (!names_->host_allowed(host)) {
            answer_error(res, 421, "this station does not answer to the host name '" + host +
                                       "' (only to its own names and to IP addresses)");
            return Outcome::Handled;
        }
        if (req.method != "POST") return Outcome::Unhandled;
        const std::string origin = req.get_header_value("Origin");
        if (!names_->origin_allowed(origin)) {
            answer_error(res, 403, "commands come from the station's own page, not from '" + origin + "'");
            return Outcome::Handled;
        }
        const std::optional<std::string> token = carried_token(req);
        if (!token) {
            answer_error(res, 401, "commands need the operator token (Authorization: Bearer TOKEN, printed at start)");
            return Outcome::Handled;
        }
        if (!equal_in_constant_time(*token, options_.token)) {
            answer_error(res, 403, "wrong operator token");
            return Outcome::Handled;
        }
        if (!req.has_header("Content-Length") && req.get_header_value("Transfer-Encoding") != "chunked") {
            answer_error(res, 411, "a POST needs a Content-Length (an empty body for commands without one: curl -d '')");
            return Outcome::Handled;
        }
        return Outcome::Unhandled;
    });
}

void WebServer::add_views() {
    httplib::Server& s = *server_;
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

    s.Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
        json state = backend_.state();
        state["operator"] = operator_token(req);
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
    const auto no_slot = [this](httplib::Response& res) {
        res.set_header("Retry-After", "10");
        answer_error(res, 503, std::to_string(options_.max_streams) + " streams are being watched: no more at once");
    };
    s.Get("/stream.mjpg", [this, first_frame, no_slot](const httplib::Request& req, httplib::Response& res) {
        auto slot = take_stream_slot();
        if (!slot) return no_slot(res);
        LiveCamera camera;
        const auto first = first_frame(req, res, camera);
        if (!first) return;
        res.set_header("Cache-Control", "no-store");
        res.set_content_provider("multipart/x-mixed-replace; boundary=nbvframe",
                                 [this, camera, frame = first, slot](std::size_t, httplib::DataSink& sink) mutable {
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
    s.Get("/events", [this, no_slot](const httplib::Request&, httplib::Response& res) {
        auto slot = take_stream_slot();
        if (!slot) return no_slot(res);
        res.set_header("Cache-Control", "no-store");
        res.set_header("X-Accel-Buffering", "no");
        res.set_chunked_content_provider("text/event-stream", [this, slot](std::size_t, httplib::DataSink& sink) {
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

}

}  // namespace nbv::station
