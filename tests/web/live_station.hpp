#pragma once
// A supervised exploration served on a real loopback port, in this process: the two-room test
// world, the paper's planner, the operator loop on its own thread, the pictures and the server;
// and a small HTTP client for the tests.
#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "test_worlds.hpp"
#include "web/live_views.hpp"
#include "web/operator_loop.hpp"
#include "web/web_server.hpp"

// After Eigen: <resolv.h>, which httplib brings in, defines a macro _res that Eigen's names clash with.
#include <httplib.h>

namespace nbv::testing {

class LiveStation {
public:
    /// Starts the mission at once unless `start_now` is false (then start()). By default in the
    /// two-room world from (2, 2), facing east.
    explicit LiveStation(bool auto_approve = false, int max_scans = 30, bool start_now = true,
                         drivers::WorldMesh world = two_rooms_with_door(), Pose2 start_pose = {2.0, 2.0, 0.0})
        : world_(std::move(world)),
          sim_(world_, start_pose, robot_),
          mission_(sim_.scanner(), sim_.camera(), sim_.base(), robot_, planner_, params(max_scans, world_.floor_z())),
          loop_(mission_, station::OperatorLoopOptions{auto_approve}),
          views_(loop_),
          server_(loop_, views_, server_options()) {
        mission_.on_image([this](const TakenImage& image) { loop_.add_image(image); });
        if (start_now) start();
    }
    void start() { thread_ = std::thread([this] { loop_.run(); }); }
    ~LiveStation() {
        loop_.shut_down();
        if (thread_.joinable()) thread_.join();
        server_.stop();
        views_.stop();
    }
    station::WebServer& server() { return server_; }
    station::OperatorLoop& loop() { return loop_; }
    const std::string& token() const { return server_.token(); }
    /// The robot's true pose (the simulator's; for checking where it went).
    Pose2 true_pose() const { return sim_.true_pose(); }
    /// Waits until the mission has ended.
    void join() {
        if (thread_.joinable()) thread_.join();
    }

private:
    static MissionParams params(int max_scans, double floor_z) {
        MissionParams p;
        p.max_scans = max_scans;
        p.grid.floor_z_m = floor_z;
        return p;
    }
    static station::WebServerOptions server_options() {
        station::WebServerOptions o;
        o.port = 0;
        o.static_dir = std::filesystem::path(NBV_ASSETS_DIR_FOR_TESTS) / "web";
        return o;
    }
    drivers::WorldMesh world_;
    RobotDescription robot_;
    drivers::SimulatedRobot sim_;
    NbvPlanner planner_;
    Mission mission_;
    station::OperatorLoop loop_;
    station::LiveViews views_;
    station::WebServer server_;
    std::thread thread_;
};

struct Answer {
    int status = 0;
    nlohmann::json body;
    std::string raw;
};

class ApiClient {
public:
    ApiClient(int port, std::string token) : client_("127.0.0.1", port), token_(std::move(token)) {
        client_.set_read_timeout(std::chrono::seconds(120));
    }
    Answer get(const std::string& path) { return to_answer(client_.Get(path.c_str())); }
    /// POST with the token (none when `token` is ""), a JSON body unless `body` is empty.
    Answer post(const std::string& path, const std::string& body = "", const std::string* token = nullptr,
                const std::string& type = "application/json") {
        httplib::Headers headers;
        const std::string& t = token ? *token : token_;
        if (!t.empty()) headers.emplace("Authorization", "Bearer " + t);
        return to_answer(client_.Post(path.c_str(), headers, body, type.c_str()));
    }
    nlohmann::json state() { return get("/api/state").body; }
    /// Polls the state until `ready` holds (true) or the timeout passes (false).
    bool wait_for(const std::function<bool(const nlohmann::json&)>& ready, std::chrono::seconds timeout) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (std::chrono::steady_clock::now() < end) {
            if (ready(state())) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        return false;
    }
    bool wait_for_pending(std::chrono::seconds timeout = std::chrono::seconds(120)) {
        return wait_for([](const nlohmann::json& s) { return s["phase"] == "waiting" && !s["pending"].is_null(); }, timeout);
    }
    httplib::Client& raw() { return client_; }

private:
    static Answer to_answer(const httplib::Result& r) {
        Answer a;
        if (!r) return a;
        a.status = r->status;
        a.raw = r->body;
        a.body = nlohmann::json::parse(r->body, nullptr, false);
        return a;
    }
    httplib::Client client_;
    std::string token_;
};

}  // namespace nbv::testing
