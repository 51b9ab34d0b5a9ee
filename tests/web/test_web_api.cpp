// The web station's HTTP API on a real loopback port, against a live supervised exploration of
// the two-room test world: watching without the token, commands with it, approvals, overrides
// (valid and refused), door decisions, pause and resume, stop, and malformed requests.
#include <gtest/gtest.h>

#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/engine/robot_description.hpp"
#include "live_station.hpp"
#include "web/review_backend.hpp"

namespace nbv::testing {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

// Approves views until a door transition is pending (false if none comes).
bool approve_until_door(ApiClient& api, int max_steps = 30) {
    for (int k = 0; k < max_steps; ++k) {
        if (!api.wait_for_pending()) return false;
        const json s = api.state();
        if (s["pending"]["kind"] == "door") return true;
        if (s["pending"]["kind"] == "finish") return false;
        EXPECT_EQ(api.post("/api/approve").status, 200);
    }
    return false;
}

TEST(WebApi, WatchingNeedsNoTokenButCommandsDo) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(api.wait_for_pending());
    const Answer state = api.get("/api/state");
    ASSERT_EQ(state.status, 200);
    EXPECT_FALSE(state.body["operator"].get<bool>());
    EXPECT_EQ(state.body["pending"]["kind"], "view");
    EXPECT_EQ(state.body["mode"], "MakeFirstScan");

    const std::string none, wrong = "0123456789abcdef0123456789abcdef";
    const Answer without = api.post("/api/approve", "", &none);
    EXPECT_EQ(without.status, 401);
    EXPECT_NE(without.body["error"].get<std::string>().find("token"), std::string::npos);
    EXPECT_EQ(api.post("/api/approve", "", &wrong).status, 403);
    EXPECT_EQ(api.post("/api/stop", "", &wrong).status, 403);
    // Nothing happened.
    const json after = api.state();
    EXPECT_EQ(after["phase"], "waiting");
    EXPECT_EQ(after["scans"], 0);

    // The token as a cookie works too.
    httplib::Headers cookie{{"Cookie", "theme=dark; nbv_token=" + station.token()}};
    auto r = api.raw().Post("/api/approve", cookie, "", "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
}

TEST(WebApi, ApprovalExecutesTheProposalAndIsLogged) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(api.wait_for_pending());
    const Answer approved = api.post("/api/approve");
    ASSERT_EQ(approved.status, 200) << approved.raw;
    EXPECT_TRUE(approved.body["ok"].get<bool>());
    ASSERT_TRUE(api.wait_for_pending());
    const json s = api.state();
    EXPECT_GE(s["scans"].get<int>(), 1);
    EXPECT_EQ(s["mode"], "FastRoomScan");
    EXPECT_DOUBLE_EQ(s["robot"]["radius_m"].get<double>(), RobotDescription{}.footprint_radius_m);  // the page draws it
    bool logged = false;
    for (const json& e : s["log"]) logged |= e["event"] == "operator" && e["text"].get<std::string>().rfind("approved", 0) == 0;
    EXPECT_TRUE(logged);
    // A second approval while nothing is pending in between is answered, not queued: it
    // approves the new proposal or says why not.
    const Answer again = api.post("/api/approve");
    EXPECT_TRUE(again.status == 200 || again.status == 409) << again.raw;
}

TEST(WebApi, OverrideIsCheckedAndTheRobotGoesWhereItWasTold) {
    // A 12 x 4 m hall: the first ring from (2, 2) leaves its far end (beyond the 8 m range)
    // unknown, so a view is proposed next (in the two rooms the ring sees all of room A and the
    // door is next).
    LiveStation station(false, 30, true, testing::box_room(12.0f, 4.0f, 2.6f));
    ApiClient api(station.server().port(), station.token());
    // The first ring: three images at the start, then a view of the hall is proposed.
    for (int k = 0; k < 2; ++k) {
        ASSERT_TRUE(api.wait_for_pending());
        ASSERT_EQ(api.post("/api/approve").status, 200);
    }
    ASSERT_TRUE(api.wait_for_pending());
    const json rated = api.state();
    ASSERT_GE(rated["scans"].get<int>(), 3);
    // A rated view, with the rating's parts and the mode's weights for the page.
    const json& rating = rated["pending"]["rating"];
    ASSERT_TRUE(rating.is_object()) << rated["pending"].dump();
    EXPECT_NEAR(rating["wall_part"].get<double>() + rating["gain"].get<double>(), rating["G"].get<double>(), 1e-6);
    EXPECT_GT(rating["t_h"].get<int>() + rating["t_u"].get<int>(), 0);
    EXPECT_EQ(rated["rating_weights"]["w_u"], 1.0);
    EXPECT_EQ(rated["rating_weights"]["d_r_m"], 8.0);

    // Malformed and out of range: 400 with a message naming the problem.
    const auto bad = [&](const std::string& body, const std::string& says, const std::string& type = "application/json") {
        const Answer a = api.post("/api/override", body, nullptr, type);
        EXPECT_EQ(a.status, 400) << body << " -> " << a.raw;
        EXPECT_NE(a.body.value("error", std::string()).find(says), std::string::npos) << a.raw;
    };
    bad("{\"x\": 3.0, \"y\": ", "malformed JSON");
    bad("[1, 2, 3]", "JSON object");
    bad("{\"x\": 3.0, \"y\": 2.0}", "missing \"yaw\"");
    bad("{\"x\": \"3\", \"y\": 2.0, \"yaw\": 0}", "\"x\" must be a number");
    bad("{\"x\": 3.0, \"y\": 2.0, \"yaw\": 1000}", "out of range");
    bad("{\"x\": 300.0, \"y\": 2.0, \"yaw\": 0}", "outside the grid");
    bad("x=3&y=2&yaw=0", "Content-Type", "application/x-www-form-urlencoded");

    // On the wall: refused with why (422), and the proposal still waits.
    const Answer wall = api.post("/api/override", R"({"x": 0.03, "y": 2.0, "yaw": 0})");
    EXPECT_EQ(wall.status, 422) << wall.raw;
    EXPECT_FALSE(wall.body.value("error", std::string()).empty());
    EXPECT_EQ(api.state()["phase"], "waiting");

    // A valid view: taken there, and the log says so.
    const Answer ok = api.post("/api/override", R"({"x": 3.5, "y": 1.2, "yaw": 90})");
    ASSERT_EQ(ok.status, 200) << ok.raw;
    ASSERT_TRUE(api.wait_for_pending());
    const Pose2 truth = station.true_pose();
    EXPECT_NEAR(truth.x_m, 3.5, 0.15);
    EXPECT_NEAR(truth.y_m, 1.2, 0.15);
    EXPECT_NEAR(std::abs(wrap_angle(truth.yaw_rad - M_PI / 2)), 0.0, 0.1);
    const json s = api.state();
    bool refused = false, accepted = false;
    for (const json& e : s["log"]) {
        if (e["event"] != "operator") continue;
        const std::string text = e["text"];
        refused |= text.find("override to (0.03, 2.00") != std::string::npos && text.find("refused") != std::string::npos;
        accepted |= text.rfind("override: the view at (3.50, 1.20, 90 deg)", 0) == 0;
    }
    EXPECT_TRUE(refused);
    EXPECT_TRUE(accepted);
}

TEST(WebApi, DoorTransitionsAreApprovedOrRefused) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(approve_until_door(api)) << api.state().dump(1);
    const json pending = api.state()["pending"];
    const int door = pending["door"];
    // Not a door decision / the wrong door / a malformed one.
    EXPECT_EQ(api.post("/api/door", json{{"id", door + 5}, {"approve", true}}.dump()).status, 400);
    EXPECT_EQ(api.post("/api/door", json{{"id", door}, {"approve", "yes"}}.dump()).status, 400);
    EXPECT_EQ(api.post("/api/door", R"({"approve": true})").status, 400);

    // Refused: the door is marked and the planner does not propose it again.
    const Answer refused = api.post("/api/door", json{{"id", door}, {"approve", false}}.dump());
    ASSERT_EQ(refused.status, 200) << refused.raw;
    ASSERT_TRUE(api.wait_for_pending());
    json s = api.state();
    EXPECT_TRUE(s["doors"][door]["refused"].get<bool>());
    EXPECT_FALSE(s["pending"]["kind"] == "door" && s["pending"]["door"] == door);
}

TEST(WebApi, AnApprovedDoorIsCrossed) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(approve_until_door(api)) << api.state().dump(1);
    const int door = api.state()["pending"]["door"];
    const Answer approved = api.post("/api/door", json{{"id", door}, {"approve", true}}.dump());
    ASSERT_EQ(approved.status, 200) << approved.raw;
    ASSERT_TRUE(api.wait_for_pending());
    const json s = api.state();
    EXPECT_TRUE(s["doors"][door]["used"].get<bool>());
    EXPECT_GT(station.true_pose().x_m, 5.1) << "the robot is in the second room";
    EXPECT_EQ(s["refused_motions"], 0);
}

TEST(WebApi, PauseHoldsApprovalsUntilResumeAndStopEndsTheMission) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(api.wait_for_pending());
    ASSERT_EQ(api.post("/api/pause").status, 200);
    EXPECT_EQ(api.post("/api/pause").status, 409);
    const Answer held = api.post("/api/approve");
    EXPECT_EQ(held.status, 409);
    EXPECT_NE(held.body["error"].get<std::string>().find("paused"), std::string::npos);
    EXPECT_TRUE(api.state()["paused"].get<bool>());
    ASSERT_EQ(api.post("/api/resume").status, 200);
    EXPECT_EQ(api.post("/api/resume").status, 409);
    ASSERT_TRUE(api.wait_for_pending());
    ASSERT_EQ(api.post("/api/approve").status, 200);
    ASSERT_TRUE(api.wait_for_pending());

    ASSERT_EQ(api.post("/api/stop").status, 200);
    ASSERT_TRUE(api.wait_for([](const json& s) { return s["phase"] == "ended"; }, 30s));
    const json s = api.state();
    EXPECT_EQ(s["end_reason"], "stopped by the operator");
    EXPECT_EQ(api.post("/api/approve").status, 409);
    EXPECT_EQ(api.post("/api/stop").status, 409);
    std::vector<std::string> actions;
    for (const json& e : s["log"]) if (e["event"] == "operator") actions.push_back(e["text"]);
    ASSERT_GE(actions.size(), 4u);
    EXPECT_EQ(actions[0], "paused");
    EXPECT_EQ(actions[1], "resumed");
    EXPECT_EQ(actions.back(), "stop");
}

TEST(WebApi, BadRequestsGetClearAnswers) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    EXPECT_EQ(api.get("/api/nothing").status, 404);
    EXPECT_EQ(api.get("/../CMakeLists.txt").status, 404);
    EXPECT_EQ(api.get("/%2e%2e/%2e%2e/CMakeLists.txt").status, 404);
    EXPECT_EQ(api.get("/app.js/../../README.md").status, 404);
    EXPECT_EQ(api.get("/api/view.jpg?yaw=abc").status, 400);
    EXPECT_EQ(api.get("/api/view.jpg?w=100000").status, 400);
    const Answer big = api.post("/api/override", std::string(64 * 1024, ' '));
    EXPECT_EQ(big.status, 413);
    // The page and its files are served.
    const Answer page = api.get("/");
    EXPECT_EQ(page.status, 200);
    EXPECT_NE(page.raw.find("nbv-station"), std::string::npos);
    EXPECT_EQ(api.get("/app.js").status, 200);
}

TEST(WebApi, ViewsStreamAndEventsArrive) {
    LiveStation station(/*auto_approve=*/true, /*max_scans=*/4);
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(api.wait_for([](const json& s) { return s["scans"].get<int>() >= 1; }, 120s));
    const Answer grid = api.get("/api/grid.png");
    ASSERT_EQ(grid.status, 200);
    EXPECT_EQ(grid.raw.substr(1, 3), "PNG");
    EXPECT_EQ(api.get("/api/ratings.png").raw.substr(1, 3), "PNG");
    const Answer frame = api.get("/api/view.jpg?yaw=30&pitch=10&zoom=1.2&w=320&h=200");
    ASSERT_EQ(frame.status, 200) << frame.raw;
    EXPECT_EQ(static_cast<unsigned char>(frame.raw[0]), 0xFF);
    EXPECT_EQ(static_cast<unsigned char>(frame.raw[1]), 0xD8);
    // Panned across the view, the same view shows another part of the model; beyond 200 m a 400.
    const Answer panned = api.get("/api/view.jpg?yaw=30&pitch=10&zoom=1.2&panx=1.5&pany=-0.5&w=320&h=200");
    ASSERT_EQ(panned.status, 200) << panned.raw;
    EXPECT_NE(panned.raw, frame.raw);
    const Answer far = api.get("/api/view.jpg?panx=250");
    EXPECT_EQ(far.status, 400);
    EXPECT_NE(far.raw.find("panx=250"), std::string::npos) << far.raw;

    // MJPEG: a multipart part with a JPEG in it.
    std::string stream;
    httplib::Client client("127.0.0.1", station.server().port());
    client.Get("/stream.mjpg?w=320&h=200", [&](const char* data, std::size_t n) {
        stream.append(data, n);
        return stream.size() < 4000;
    });
    EXPECT_EQ(stream.rfind("--nbvframe\r\nContent-Type: image/jpeg", 0), 0u) << stream.substr(0, 80);
    // Server-Sent Events: a state event with the JSON of /api/state.
    std::string events;
    client.Get("/events", [&](const char* data, std::size_t n) {
        events.append(data, n);
        return events.find("\n\n", events.find("event: state")) == std::string::npos;
    });
    const std::size_t at = events.find("event: state\ndata: ");
    ASSERT_NE(at, std::string::npos) << events.substr(0, 200);
    const json state = json::parse(events.substr(at + 19, events.find('\n', at + 19) - at - 19));
    EXPECT_EQ(state["station"], "live");
}

TEST(WebApi, AReviewServesTheSessionButTakesNoCommands) {
    station::ReviewBackend review(NBV_TEST_SESSION_DIR);
    station::LiveViews views(review);
    station::WebServerOptions options;
    options.port = 0;
    options.static_dir = std::filesystem::path(NBV_ASSETS_DIR_FOR_TESTS) / "web";
    station::WebServer server(review, views, options);
    ApiClient api(server.port(), server.token());
    const json s = api.state();
    EXPECT_EQ(s["station"], "review");
    EXPECT_EQ(s["scans"], 3);
    EXPECT_FALSE(s["commandable"].get<bool>());
    EXPECT_EQ(api.post("/api/approve").status, 409);
    EXPECT_EQ(api.post("/api/override", R"({"x": 1, "y": 1, "yaw": 0})").status, 409);
    EXPECT_EQ(api.get("/api/grid.png").status, 200);
    server.stop();
    views.stop();
}

TEST(WebApi, AReviewsRobotIsTheSessionsRobotFile) {
    // The same images with a robot file whose scanner sits 0.1 m further forward: the review's
    // robot pose and the robot its 3D view places the pose markers with are that robot's.
    const auto dir = testing::temp_dir("review_robot");
    const std::filesystem::path copy = dir / "room_a";
    std::filesystem::copy(NBV_TEST_SESSION_DIR, copy, std::filesystem::copy_options::recursive);
    RobotDescription moved;
    moved.T_robot_scanner.translation().x() += 0.1;
    drivers::write_file_atomically(copy / "robot.yaml", drivers::robot_file_text(moved));
    const station::ReviewBackend plain(NBV_TEST_SESSION_DIR), with_file(copy);
    const auto a = plain.snapshot(), b = with_file.snapshot();
    EXPECT_TRUE(b->robot_description.T_robot_scanner.isApprox(moved.T_robot_scanner));
    EXPECT_TRUE(a->robot_description.T_robot_scanner.isApprox(RobotDescription::default_scanner_mount()));
    EXPECT_NEAR((a->robot.translation() - b->robot.translation()).norm(), 0.1, 1e-6);
}

// Found by the sanitized suite: a viewer waiting longer than forget_after had its view erased
// under it (heap-use-after-free). A view is forgotten only when nobody waits for it.
TEST(WebApi, AViewWaitedForLongerThanItsForgetTimeIsKept) {
    station::ReviewBackend review(NBV_TEST_SESSION_DIR);
    station::LiveViewOptions options;
    options.forget_after = std::chrono::milliseconds(1);
    station::LiveViews views(review, options);
    const station::LiveCamera camera{0, 0, 100, 64, 48};
    const auto first = views.frame(camera, 0, std::chrono::seconds(120));
    ASSERT_TRUE(first);
    EXPECT_FALSE(first->jpeg.empty()) << first->error;
    // No newer model: waits its 300 ms while the rendering thread looks every 100 ms for views to
    // forget, then returns the frame there is.
    const auto again = views.frame(camera, first->version, std::chrono::milliseconds(300));
    ASSERT_TRUE(again);
    EXPECT_EQ(again->version, first->version);
    views.stop();
}

TEST(WebApi, AddressesAreChecked) {
    station::WebServerOptions o;
    EXPECT_THROW(station::parse_web_address("8080", o), std::invalid_argument);
    EXPECT_THROW(station::parse_web_address("127.0.0.1:http", o), std::invalid_argument);
    EXPECT_THROW(station::parse_web_address("127.0.0.1:70000", o), std::invalid_argument);
    station::parse_web_address("0.0.0.0:9000", o);
    EXPECT_EQ(o.host, "0.0.0.0");
    EXPECT_EQ(o.port, 9000);
    EXPECT_EQ(station::make_operator_token().size(), 32u);
    EXPECT_NE(station::make_operator_token(), station::make_operator_token());
}

}  // namespace
}  // namespace nbv::testing
