#include "web/front_door.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "web/request_checks.hpp"

namespace nbv::station {
namespace {

using Clock = std::chrono::steady_clock;

void set_nonblocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK); }

// A relay forwards what it has at once (no Nagle wait for more to fill a segment).
void set_no_delay(int fd) {
    int yes = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
}

/// A short answer the door gives itself (best effort: the socket may be full or gone).
void answer_and_close(int fd, int status, const char* reason, const std::string& message) {
    const std::string body = "{\"ok\":false,\"error\":\"" + message + "\"}\n";
    const std::string text = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                             "\r\nContent-Type: application/json\r\nCache-Control: no-store\r\n" +
                             (status == 503 ? "Retry-After: 5\r\n" : "") + "Connection: close\r\nContent-Length: " +
                             std::to_string(body.size()) + "\r\n\r\n" + body;
    [[maybe_unused]] const ssize_t sent = ::send(fd, text.data(), text.size(), MSG_NOSIGNAL);
    close(fd);
}

bool iequals_prefix(const std::string& line, const char* name) {
    const std::size_t n = std::strlen(name);
    if (line.size() < n) return false;
    for (std::size_t i = 0; i < n; ++i) {
        if (std::tolower(static_cast<unsigned char>(line[i])) != std::tolower(static_cast<unsigned char>(name[i]))) return false;
    }
    return true;
}

std::string header_value(const std::string& line, std::size_t name_size) {
    std::string v = line.substr(name_size);
    v.erase(0, v.find_first_not_of(" \t"));
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.pop_back();
    return v;
}

/// The head with its Connection headers replaced by "Connection: close" (one request per
/// connection: a second request on it would pass the door unread); and whether it carries the
/// operator token.
std::string close_after_one(const std::string& head, const std::string& token, bool& operator_token) {
    std::string out, authorization, cookies;
    std::size_t from = 0;
    while (from < head.size()) {
        std::size_t end = head.find("\r\n", from);
        if (end == std::string::npos) end = head.size();
        const std::string line = head.substr(from, end - from);
        from = end + 2;
        if (line.empty()) break;  // the head's end
        if (iequals_prefix(line, "Connection:")) continue;
        if (iequals_prefix(line, "Authorization:")) authorization = header_value(line, 14);
        if (iequals_prefix(line, "Cookie:")) cookies += (cookies.empty() ? "" : "; ") + header_value(line, 7);
        out += line + "\r\n";
    }
    const std::optional<std::string> carried = carried_token(authorization, cookies);
    operator_token = carried && equal_in_constant_time(*carried, token);
    return out + "Connection: close\r\n\r\n";
}

int bind_listener(const std::string& host, int port, int& bound_port) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* found = nullptr;
    if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0 || !found) return -1;
    int fd = -1;
    for (addrinfo* a = found; a && fd < 0; a = a->ai_next) {
        fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
        if (fd < 0) continue;
        int yes = 1;
        setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        if (bind(fd, a->ai_addr, a->ai_addrlen) != 0 || listen(fd, SOMAXCONN) != 0) close(fd), fd = -1;
    }
    freeaddrinfo(found);
    if (fd < 0) return -1;
    sockaddr_storage at{};
    socklen_t size = sizeof at;
    getsockname(fd, reinterpret_cast<sockaddr*>(&at), &size);
    bound_port = ntohs(at.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&at)->sin6_port
                                               : reinterpret_cast<sockaddr_in*>(&at)->sin_port);
    set_nonblocking(fd);
    return fd;
}


int connect_to_server(int port) {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -1;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        close(fd);
        return -1;
    }
    set_nonblocking(fd);
    set_no_delay(fd);
    return fd;
}

// One side's bytes into `buffer` when poll said so; false on an error (not on the end).
bool move_in(const pollfd& p, std::string& buffer, bool& ended) {
    if (!(p.events & POLLIN) || !(p.revents & (POLLIN | POLLHUP | POLLERR))) return true;
    char bytes[65536];
    const ssize_t n = recv(p.fd, bytes, sizeof bytes, 0);
    if (n > 0) buffer.append(bytes, static_cast<std::size_t>(n));
    if (n == 0) ended = true;
    return n >= 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
}

// `buffer` out to the side when poll said it takes more; false on an error.
bool move_out(const pollfd& p, std::string& buffer, Clock::time_point& progress) {
    if (buffer.empty() || !(p.revents & (POLLOUT | POLLHUP | POLLERR))) return true;
    const ssize_t n = ::send(p.fd, buffer.data(), buffer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) buffer.erase(0, static_cast<std::size_t>(n)), progress = Clock::now();
    return n >= 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
}

// Copies both ways until the server has answered and closed, either side fails, a side with
// bytes waiting for it takes none for `stall`, or the door shuts its sockets down.
void pump(int client, int server, std::string to_server, std::chrono::milliseconds stall) {
    std::string to_client;
    bool client_ended = false, server_ended = false, server_told = false;
    auto progress = Clock::now();
    for (;;) {  // (on stop, FrontDoor::stop shuts the sockets down once answers under way are done)
        pollfd fds[2] = {{client, 0, 0}, {server, 0, 0}};
        if (!client_ended && to_server.empty()) fds[0].events |= POLLIN;
        if (!to_client.empty()) fds[0].events |= POLLOUT;
        if (!server_ended && to_client.empty()) fds[1].events |= POLLIN;
        if (!to_server.empty()) fds[1].events |= POLLOUT;
        if (poll(fds, 2, 500) < 0 && errno != EINTR) return;
        if (!move_in(fds[0], to_server, client_ended) || !move_in(fds[1], to_client, server_ended)) return;
        if (!move_out(fds[0], to_client, progress) || !move_out(fds[1], to_server, progress)) return;
        if (client_ended && to_server.empty() && !server_told) shutdown(server, SHUT_WR), server_told = true;
        if (server_ended && to_client.empty()) return;
        if (to_client.empty() && to_server.empty()) progress = Clock::now();  // idle is no stall
        if (Clock::now() - progress > stall) return;
    }
}

}  // namespace

struct FrontDoor::Pending {
    int fd = -1;
    Clock::time_point accepted;
    std::string bytes;
};

FrontDoor::FrontDoor(FrontDoorOptions options) : options_(std::move(options)) {
    listen_fd_ = bind_listener(options_.host, options_.port, port_);
    if (listen_fd_ < 0) {
        throw std::runtime_error("cannot serve on " + options_.host + ":" + std::to_string(options_.port) +
                                 " (the address is in use or not this machine's)");
    }
    if (pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0) {
        close(listen_fd_);
        throw std::runtime_error(std::string("the web station's front door: pipe: ") + std::strerror(errno));
    }
    door_ = std::thread([this] { run(); });
}

FrontDoor::~FrontDoor() { stop(); }

FrontDoorCounts FrontDoor::counts() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_;
}

void FrontDoor::stop() {
    if (stopping_.exchange(true)) return;
    [[maybe_unused]] const ssize_t w = write(wake_[1], "x", 1);
    if (door_.joinable()) door_.join();
    std::unique_lock<std::mutex> lock(mutex_);
    // Answers under way (the one to a stop command, say) finish first: the server is still up,
    // and its streams end on their own once the station stops. Then the rest are cut.
    relays_done_.wait_for(lock, std::chrono::seconds(3), [this] { return counts_.watching + counts_.operating == 0; });
    for (const int fd : relay_fds_) shutdown(fd, SHUT_RDWR);
    relays_done_.wait(lock, [this] { return counts_.watching + counts_.operating == 0; });
    lock.unlock();
    close(listen_fd_);
    close(wake_[0]), close(wake_[1]);
}

void FrontDoor::run() {
    std::vector<Pending> pending;
    std::vector<pollfd> polled;
    while (!stopping_) {
        polled.assign({{wake_[0], POLLIN, 0}, {listen_fd_, POLLIN, 0}});
        for (const Pending& p : pending) polled.push_back({p.fd, POLLIN, 0});
        const auto now = Clock::now();
        auto wait = std::chrono::milliseconds(1000);
        for (const Pending& p : pending) {
            wait = std::min(wait, std::chrono::duration_cast<std::chrono::milliseconds>(p.accepted + options_.head_deadline - now));
        }
        if (poll(polled.data(), polled.size(), static_cast<int>(std::max<long long>(wait.count(), 0) + 1)) < 0 && errno != EINTR) break;
        if (stopping_) break;
        // Heads first (those polled), then new connections, then the deadline.
        std::vector<Pending> still;
        for (std::size_t k = 0; k < pending.size(); ++k) {
            if ((polled[k + 2].revents && read_head(pending[k])) || pending[k].fd < 0) continue;
            still.push_back(std::move(pending[k]));
        }
        pending = std::move(still);
        if (polled[1].revents & POLLIN) accept_all(pending);
        const auto late = Clock::now() - options_.head_deadline;
        for (Pending& p : pending) {
            if (p.accepted > late) continue;
            answer_and_close(p.fd, 408, "Request Timeout", "the request's head did not arrive in time");
            p.fd = -1;
            std::lock_guard<std::mutex> lock(mutex_);
            ++counts_.timed_out;
        }
        pending.erase(std::remove_if(pending.begin(), pending.end(), [](const Pending& p) { return p.fd < 0; }), pending.end());
        std::lock_guard<std::mutex> lock(mutex_);
        counts_.pending = static_cast<int>(pending.size());
    }
    for (const Pending& p : pending) close(p.fd);
}

void FrontDoor::accept_all(std::vector<Pending>& pending) {
    const auto drop_oldest = [&] {
        if (pending.empty()) return false;
        close(pending.front().fd);
        pending.erase(pending.begin());
        std::lock_guard<std::mutex> lock(mutex_);
        ++counts_.dropped_pending;
        return true;
    };
    for (;;) {
        const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
            if ((errno == EMFILE || errno == ENFILE) && drop_oldest()) continue;
            return;  // EAGAIN: all taken; or out of descriptors with none to give back
        }
        if (static_cast<int>(pending.size()) >= options_.max_pending) drop_oldest();
        pending.push_back({fd, Clock::now(), {}});
    }
}

bool FrontDoor::read_head(Pending& p) {
    char buffer[4096];
    for (;;) {
        const ssize_t n = recv(p.fd, buffer, sizeof buffer, 0);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
            close(p.fd);  // gone before its head was whole
            p.fd = -1;
            return true;
        }
        if (n < 0) return false;
        p.bytes.append(buffer, static_cast<std::size_t>(n));
        const std::size_t end = p.bytes.find("\r\n\r\n");
        if (end != std::string::npos) {
            dispatch(p, end + 4);
            return true;
        }
        if (p.bytes.size() > options_.max_head_bytes) {
            answer_and_close(p.fd, 431, "Request Header Fields Too Large",
                             "the request's head is longer than " + std::to_string(options_.max_head_bytes) + " bytes");
            p.fd = -1;
            return true;
        }
    }
}

void FrontDoor::dispatch(Pending& p, std::size_t head_end) {
    bool operator_lane = false;
    std::string data = close_after_one(p.bytes.substr(0, head_end), options_.token, operator_lane) + p.bytes.substr(head_end);
    const int fd = p.fd;
    p.fd = -1;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        int& lane = operator_lane ? counts_.operating : counts_.watching;
        if (lane >= (operator_lane ? options_.max_operator : options_.max_watching)) {
            ++counts_.refused_full;
            answer_and_close(fd, 503, "Service Unavailable",
                             operator_lane ? "the operator's connections are all in use" : "too many watchers at once");
            return;
        }
        ++lane;
    }
    std::thread([this, fd, data = std::move(data), operator_lane]() mutable { relay(fd, std::move(data), operator_lane); }).detach();
}


void FrontDoor::relay(int client, std::string data, bool operator_lane) {
    const int server = connect_to_server(options_.server_port);
    if (server < 0) {
        answer_and_close(client, 502, "Bad Gateway", "the station's server does not answer");
    } else {
        set_no_delay(client);
        {
            std::lock_guard<std::mutex> lock(mutex_);
            relay_fds_.push_back(client), relay_fds_.push_back(server);
        }
        pump(client, server, std::move(data), options_.stall_timeout);
        std::lock_guard<std::mutex> lock(mutex_);
        relay_fds_.erase(std::remove_if(relay_fds_.begin(), relay_fds_.end(), [&](int fd) { return fd == client || fd == server; }),
                         relay_fds_.end());
        close(client), close(server);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    --(operator_lane ? counts_.operating : counts_.watching);
    relays_done_.notify_all();
}

}  // namespace nbv::station
