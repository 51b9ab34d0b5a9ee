// The web station against hostile but fair clients, on a real loopback port: other host names
// (DNS rebinding) and other pages' origins, bodies too large or sent in chunks, commands without
// the token answered before their body is read, malformed JSON, and more streams than it keeps
// threads for.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "live_station.hpp"
#include "web/request_checks.hpp"

namespace nbv::testing {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

/// A TCP connection to the station that sends and reads exactly what a test says.
class RawConnection {
public:
    explicit RawConnection(int port) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        connected_ = fd_ >= 0 && connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    }
    ~RawConnection() {
        if (fd_ >= 0) close(fd_);
    }
    RawConnection(const RawConnection&) = delete;
    RawConnection& operator=(const RawConnection&) = delete;
    bool connected() const { return connected_; }
    bool send_text(const std::string& text) {
        return ::send(fd_, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
    }
    /// What arrives until `until` appears, the peer closes or the time is up.
    std::string read_until(const std::string& until, std::chrono::milliseconds timeout) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (received_.find(until) == std::string::npos) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
            if (left.count() <= 0) break;
            pollfd p{fd_, POLLIN, 0};
            if (poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
            char buffer[4096];
            const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
            if (n <= 0) break;
            received_.append(buffer, static_cast<std::size_t>(n));
        }
        return received_;
    }

private:
    int fd_;
    bool connected_ = false;
    std::string received_;
};

int status_of(const std::string& response) {
    return response.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(response.c_str() + 9) : 0;
}

TEST(StationNames, HostsAndOriginsAreTheStationsOwn) {
    const station::StationNames names("127.0.0.1", 8080, {"robot.lab.example"});
    for (const char* host : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST", "[::1]:8080", "10.0.0.7", "robot.lab.example:8080", ""}) {
        EXPECT_TRUE(names.host_allowed(host)) << host;
    }
    for (const char* host : {"evil.example", "evil.example:8080", "127.0.0.1.evil.example", "[evil]:80", "localhost:99999", "localhost:x"}) {
        EXPECT_FALSE(names.host_allowed(host)) << host;
    }
    EXPECT_TRUE(names.origin_allowed(""));
    EXPECT_TRUE(names.origin_allowed("http://127.0.0.1:8080"));
    EXPECT_TRUE(names.origin_allowed("http://localhost:8080"));
    for (const char* origin : {"http://evil.example", "http://evil.example:8080", "http://127.0.0.1:3000", "http://localhost",
                               "https://127.0.0.1:8080", "null", "file://"}) {
        EXPECT_FALSE(names.origin_allowed(origin)) << origin;
    }
}

TEST(WebHostile, OtherHostNamesAndOtherPagesOriginsAreRefused) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(api.wait_for_pending());
    auto& raw = api.raw();
    const auto evil_host = raw.Get("/api/state", httplib::Headers{{"Host", "evil.example"}});
    ASSERT_TRUE(evil_host);
    EXPECT_EQ(evil_host->status, 421);
    EXPECT_NE(json::parse(evil_host->body)["error"].get<std::string>().find("evil.example"), std::string::npos);
    const std::string own = "localhost:" + std::to_string(station.server().port());
    EXPECT_EQ(raw.Get("/api/state", httplib::Headers{{"Host", own}})->status, 200);

    // A form on another page posts with the operator's cookie: refused, nothing happens.
    const httplib::Headers cross{{"Cookie", "nbv_token=" + station.token()}, {"Origin", "http://evil.example"}};
    const auto refused = raw.Post("/api/pause", cross, "", "text/plain");
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->status, 403);
    EXPECT_EQ(api.state()["paused"], false);
    // The station's own page may.
    const std::string origin = "http://127.0.0.1:" + std::to_string(station.server().port());
    const auto same = raw.Post("/api/pause", httplib::Headers{{"Cookie", "nbv_token=" + station.token()}, {"Origin", origin}}, "",
                               "text/plain");
    ASSERT_TRUE(same);
    EXPECT_EQ(same->status, 200) << same->body;
    EXPECT_EQ(api.state()["paused"], true);
}

TEST(WebHostile, BodiesAreCappedAndTheTokenIsCheckedBeforeABodyIsRead) {
    LiveStation station;
    const int port = station.server().port();
    ApiClient api(port, station.token());
    ASSERT_TRUE(api.wait_for_pending());
    // Without the token: answered from the head alone, while the announced 200 MB never come.
    RawConnection upload(port);
    ASSERT_TRUE(upload.connected());
    ASSERT_TRUE(upload.send_text("POST /api/override HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                                 "Transfer-Encoding: chunked\r\n\r\nc800000\r\n{\"x\": 1"));
    const std::string answer = upload.read_until("\r\n\r\n", 10s);
    EXPECT_EQ(status_of(answer), 401) << answer.substr(0, 80);

    // With it: a chunked body beyond the limit is cut off with 413, as one with a length is.
    httplib::Client client("127.0.0.1", port);
    client.set_read_timeout(30s);
    const httplib::Headers auth{{"Authorization", "Bearer " + station.token()}};
    std::size_t offered = 0;
    const std::size_t ten_mb = 10u << 20;
    const auto chunked = client.Post(
        "/api/override", auth,
        [&](std::size_t, httplib::DataSink& sink) {
            const std::string part(64 * 1024, ' ');
            while (offered < ten_mb && sink.is_writable()) {
                if (!sink.write(part.data(), part.size())) return false;
                offered += part.size();
            }
            sink.done();
            return true;
        },
        "application/json");
    if (chunked) {  // or the station closed the connection while the client was still sending
        EXPECT_EQ(chunked->status, 413) << chunked->body;
    }
    EXPECT_EQ(api.post("/api/override", std::string(64 * 1024, ' ')).status, 413);
    // A POST with neither a length nor chunks: 411, naming what to send.
    RawConnection no_length(port);
    ASSERT_TRUE(no_length.send_text("POST /api/approve HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " +
                                    station.token() + "\r\n\r\n"));
    const std::string length_answer = no_length.read_until("}", 10s);
    EXPECT_EQ(status_of(length_answer), 411) << length_answer.substr(0, 80);
    EXPECT_NE(length_answer.find("Content-Length"), std::string::npos);
    // Nothing of it was obeyed.
    EXPECT_EQ(api.state()["scans"], 0);
}

TEST(WebHostile, MalformedJsonIsA400WithAMessage) {
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    ASSERT_TRUE(api.wait_for_pending());
    for (const std::string& body : {std::string(R"({"x": 1e309, "y": 0, "yaw": 0})"), std::string("\xff\xfe"),
                                   std::string("{\"x\": \"\xff\xfe\"}"), std::string("{\"x\": 1,"), std::string("[1, 2]")}) {
        const Answer a = api.post("/api/override", body);
        EXPECT_EQ(a.status, 400) << a.raw;
        ASSERT_TRUE(a.body.is_object()) << a.raw;  // the answer itself is valid JSON
        EXPECT_FALSE(a.body["error"].get<std::string>().empty());
    }
    EXPECT_EQ(api.state()["scans"], 0);
}

TEST(WebHostile, StreamsBeyondTheirSlotsGet503AndTheOperatorIsStillServed) {
    LiveStation station;
    const int port = station.server().port();
    ApiClient api(port, station.token());
    ASSERT_TRUE(api.wait_for_pending());
    const station::WebServerOptions defaults;
    std::vector<std::unique_ptr<RawConnection>> viewers;
    for (int k = 0; k < defaults.max_streams; ++k) {
        viewers.push_back(std::make_unique<RawConnection>(port));
        ASSERT_TRUE(viewers.back()->send_text("GET /events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
        ASSERT_NE(viewers.back()->read_until("retry:", 10s).find("retry:"), std::string::npos) << "viewer " << k;
    }
    RawConnection one_more(port);
    ASSERT_TRUE(one_more.send_text("GET /events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
    const std::string refused = one_more.read_until("}", 10s);
    EXPECT_EQ(status_of(refused), 503) << refused.substr(0, 80);
    EXPECT_NE(refused.find("Retry-After"), std::string::npos);
    // The operator still watches and commands.
    EXPECT_EQ(api.get("/api/state").status, 200);
    EXPECT_EQ(api.post("/api/approve").status, 200);
    // A slot freed is a slot taken again: a stream notices its viewer gone when a write fails
    // (the next state, or the keep-alive comment every 15 s).
    viewers.pop_back();
    bool taken = false;
    for (int k = 0; k < 45 && !taken; ++k) {
        RawConnection again(port);
        ASSERT_TRUE(again.send_text("GET /events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
        taken = again.read_until("retry:", 10s).find("retry:") != std::string::npos;
        if (!taken) std::this_thread::sleep_for(1s);
    }
    EXPECT_TRUE(taken);
}


// The front door's own answers: a head longer than 16 KiB gets 431 at once, one that is not
// whole within 10 s gets 408, each with a JSON message, and the connection is closed.
TEST(WebHostile, HeadsTooLongOrTooSlowAreAnsweredAndClosed) {
    LiveStation station;
    const int port = station.server().port();
    RawConnection long_head(port);
    ASSERT_TRUE(long_head.send_text("GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Pad: " + std::string(17 * 1024, 'a')));
    const std::string too_long = long_head.read_until("}", 10s);
    EXPECT_EQ(status_of(too_long), 431) << too_long.substr(0, 80);
    EXPECT_NE(too_long.find("16384 bytes"), std::string::npos) << too_long;
    RawConnection slow(port);
    ASSERT_TRUE(slow.send_text("GET /api/state HTTP/1.1\r\nHo"));
    const std::string late = slow.read_until("}", 20s);
    EXPECT_EQ(status_of(late), 408) << late.substr(0, 80);
    EXPECT_NE(late.find("did not arrive in time"), std::string::npos) << late;
}

TEST(WebHostile, AFloodOfSlowClientsAndViewersLeavesTheOperatorServedWithin1s) {
    LiveStation station;
    const int port = station.server().port();
    ApiClient api(port, station.token());
    ASSERT_TRUE(api.wait_for_pending());
    ASSERT_EQ(api.post("/api/approve").status, 200);
    ASSERT_TRUE(api.wait_for([](const json& s) { return s["scans"].get<int>() >= 1 && s["phase"] == "waiting"; }, 120s));
    // 100 clients that send their head a byte every 2 s, and 100 viewers of the stream.
    std::vector<std::unique_ptr<RawConnection>> slow, viewers;
    for (int k = 0; k < 100; ++k) {
        slow.push_back(std::make_unique<RawConnection>(port));
        ASSERT_TRUE(slow.back()->send_text("GET /api/state HTTP/1.1\r\nHo"));
        viewers.push_back(std::make_unique<RawConnection>(port));
        ASSERT_TRUE(viewers.back()->send_text("GET /stream.mjpg?w=320&h=200 HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
    }
    std::atomic<bool> done{false};
    std::thread drip([&] {
        while (!done) {
            for (auto& c : slow) c->send_text("s");
            for (int k = 0; k < 20 && !done; ++k) std::this_thread::sleep_for(100ms);
        }
    });
    std::this_thread::sleep_for(2s);  // the viewers hold their streams, the slow ones their heads
    httplib::Client operator_client("127.0.0.1", port);
    operator_client.set_connection_timeout(1s);
    operator_client.set_read_timeout(1s);
    operator_client.set_write_timeout(1s);
    const httplib::Headers auth{{"Authorization", "Bearer " + station.token()}};
    const auto state = operator_client.Get("/api/state", auth);
    const auto approved = operator_client.Post("/api/approve", auth, "", "application/json");
    done = true;
    drip.join();
    ASSERT_TRUE(state) << "the operator's state did not come within 1 s: " << httplib::to_string(state.error());
    EXPECT_EQ(state->status, 200);
    ASSERT_TRUE(approved) << "the operator's approval was not answered within 1 s: " << httplib::to_string(approved.error());
    EXPECT_EQ(approved->status, 200) << approved->body;
}

}  // namespace
}  // namespace nbv::testing
