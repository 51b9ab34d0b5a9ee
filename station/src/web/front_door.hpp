#pragma once
// The web station's front door: the public socket, in front of the HTTP server (which listens on
// loopback only). It reads each request's head itself, all connections in one poll loop, so a
// client that sends its head slowly holds no server thread; a head must arrive whole within
// head_deadline. A whole head is relayed to the server (one request per connection) in one of
// two lanes, each with its own bounded number of connections at once: the operator's (the head
// carries the operator token) and everyone else's. A full lane is answered 503 at once, so no
// number of viewers or slow clients can take the operator's lane.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace nbv::station {

struct FrontDoorOptions {
    std::string host = "127.0.0.1";  ///< the public address
    int port = 0;                    ///< 0: any free port
    int server_port = 0;             ///< the HTTP server's, on 127.0.0.1
    std::string token;               ///< the operator's: its requests take the operator's lane
    std::chrono::milliseconds head_deadline{10000};  ///< from accept to the head's end (else 408)
    std::size_t max_head_bytes = 16 * 1024;          ///< a longer head gets 431
    int max_pending = 512;    ///< heads still coming; beyond, the oldest connection is dropped
    int max_watching = 40;    ///< relayed connections without the token at once (beyond: 503)
    int max_operator = 8;     ///< relayed connections with the token at once (beyond: 503)
    std::chrono::milliseconds stall_timeout{10000};  ///< a peer that takes nothing for this long is dropped
};

/// Relays counted by lane, for tests and logs.
struct FrontDoorCounts {
    int pending = 0, watching = 0, operating = 0;
    long long refused_full = 0, timed_out = 0, dropped_pending = 0;
};

class FrontDoor {
public:
    /// Binds host:port; throws std::runtime_error naming the address when it cannot.
    explicit FrontDoor(FrontDoorOptions options);
    ~FrontDoor();
    FrontDoor(const FrontDoor&) = delete;
    FrontDoor& operator=(const FrontDoor&) = delete;

    int port() const { return port_; }
    FrontDoorCounts counts() const;
    /// Closes the door and every relay, and waits for their threads (idempotent).
    void stop();

private:
    struct Pending;
    void run();
    void accept_all(std::vector<Pending>& pending);
    /// Reads what `p` sent; true when it is done with (relayed, answered or dropped).
    bool read_head(Pending& p);
    void dispatch(Pending& p, std::size_t head_end);
    void relay(int client, std::string head_and_more, bool operator_lane);

    FrontDoorOptions options_;
    int listen_fd_ = -1, wake_[2] = {-1, -1};
    int port_ = 0;
    std::atomic<bool> stopping_{false};
    mutable std::mutex mutex_;
    std::condition_variable relays_done_;
    std::vector<int> relay_fds_;  ///< every relay's sockets, shut down on stop
    FrontDoorCounts counts_;
    std::thread door_;
};

}  // namespace nbv::station
