#pragma once
// The web station's HTTP side (cpp-httplib): the page and its static files, the state as JSON,
// the live 3D view as MJPEG or single JPEG frames, the grid and heat map as PNGs, Server-Sent
// Events, and the operator's commands, which need the operator token. The only HTTP code.
//
//   GET  /                  the page (assets/web/index.html); other files of assets/web by name
//   GET  /api/state         JSON: mode, phase, pending decision, robot, doors, scans, log tail
//   GET  /api/grid.png      the attributed grid, one pixel per cell, north up
//   GET  /api/ratings.png   the rating heat map over the same pixels (RGBA)
//   GET  /api/view.jpg      one frame of the 3D view  (?yaw=DEG&pitch=DEG&zoom=F&w=PX&h=PX)
//   GET  /stream.mjpg       the 3D view as MJPEG, a frame whenever it changes (same query)
//   GET  /events            Server-Sent Events: "state" with /api/state's body on each change
//   POST /api/approve, /api/pause, /api/resume, /api/stop
//   POST /api/override      {"x": m, "y": m, "yaw": deg}
//   POST /api/door          {"id": n, "approve": true|false}
// Commands carry "Authorization: Bearer TOKEN" or the cookie nbv_token=TOKEN; without it one
// can watch but not command (401; a wrong token 403). Before any body is read: a Host that is
// not one of the station's names gets 421 (DNS rebinding), a command from another page's Origin
// 403, one without a length 411; bodies beyond max_body_bytes get 413, chunked or not. Streams
// beyond max_streams get 503. The public socket is a FrontDoor (front_door.hpp): heads read
// without a thread each, within a deadline, and relayed in the operator's lane (with the token)
// or the watchers' lane, so that no number of slow clients or viewers locks the operator out.
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "web/front_door.hpp"
#include "web/live_views.hpp"
#include "web/request_checks.hpp"
#include "web/station_backend.hpp"

namespace httplib {
class Server;
struct Request;
}

namespace nbv::station {

struct WebServerOptions {
    std::string host = "127.0.0.1";
    int port = 8080;                       ///< 0: any free port (port() tells which)
    std::string token;                     ///< the operator's; empty: make one
    std::filesystem::path static_dir;      ///< the page's files (assets/web)
    std::size_t max_body_bytes = 16 * 1024;///< larger request bodies get 413
    int threads = 48;                      ///< requests served at once (streams hold one each)
    int operator_connections = 8;          ///< of those, kept for requests with the token
    int max_streams = 24;                  ///< MJPEG and event streams at once (more get 503)
    std::size_t max_head_bytes = 16 * 1024;///< a longer request head gets 431
    /// Host names it answers to beyond IP addresses, localhost, `host` and this machine's name
    /// (a DNS name of the robot, for example); any other Host gets 421.
    std::vector<std::string> host_names;
};

/// "HOST:PORT" (PORT 0 to 65535) into the options; throws std::invalid_argument naming what is wrong.
void parse_web_address(const std::string& text, WebServerOptions& options);
/// 128 random bits as 32 hex digits.
std::string make_operator_token();

class WebServer {
public:
    /// Binds the address and starts serving on its own threads; throws std::runtime_error when
    /// the address cannot be bound or the static folder lacks index.html.
    WebServer(StationBackend& backend, LiveViews& views, WebServerOptions options);
    ~WebServer();
    WebServer(const WebServer&) = delete;
    WebServer& operator=(const WebServer&) = delete;

    int port() const { return port_; }
    /// The HTTP server's own port behind the front door (127.0.0.1; for measuring the door).
    int server_port() const { return server_port_; }
    const std::string& token() const { return options_.token; }
    /// http://HOST:PORT/
    std::string url() const;
    /// Ends the streams and stops serving (idempotent).
    void stop();

private:
    void add_routes();
    void add_checks();
    void add_views();
    void add_commands();
    bool operator_token(const httplib::Request& req) const;
    /// A stream's slot, held as long as the stream lasts; null (after a 503) when all are taken.
    std::shared_ptr<void> take_stream_slot();

    StationBackend& backend_;
    LiveViews& views_;
    WebServerOptions options_;
    std::unique_ptr<httplib::Server> server_;
    std::unique_ptr<FrontDoor> front_;
    std::optional<StationNames> names_;  ///< known once the port is
    std::atomic<bool> stopping_{false};
    std::atomic<int> streams_{0};
    int port_ = 0, server_port_ = 0;
    std::thread listener_;
};

}  // namespace nbv::station
