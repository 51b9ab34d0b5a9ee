#pragma once
// A ROS 1 master for tests: `roscore` on a free loopback port with a temporary ROS_HOME, started
// once per test process and stopped (its whole process group, by id) when the process ends. The
// environment's ROS_MASTER_URI, ROS_IP and ROS_HOME point at it, for this process's node and the
// processes it starts.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "test_worlds.hpp"

extern char** environ;

namespace nbv::testing {

/// Starts `exe ARGS...` (found on PATH where `search_path`) in a process group of its own, its
/// output into `log`; its pid, -1 where it could not start.
inline pid_t spawn_in_own_group(const std::string& exe, std::vector<std::string> args, const std::filesystem::path& log,
                                bool search_path) {
    args.insert(args.begin(), exe);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&files, 1, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);  // its children go with it
    pid_t pid = -1;
    const int r = search_path ? posix_spawnp(&pid, exe.c_str(), &files, &attr, argv.data(), environ)
                              : posix_spawn(&pid, exe.c_str(), &files, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    return r == 0 ? pid : -1;
}

class RosMaster {
public:
    RosMaster() {
        port_ = free_port();
        home_ = temp_dir("ros-home");
        uri_ = "http://127.0.0.1:" + std::to_string(port_);
        setenv("ROS_MASTER_URI", uri_.c_str(), 1);
        setenv("ROS_IP", "127.0.0.1", 1);
        setenv("ROS_HOME", home_.c_str(), 1);
        unsetenv("ROS_HOSTNAME");
        const std::string log = (home_ / "roscore.log").string();
        pid_ = spawn_in_own_group("roscore", {"-p", std::to_string(port_)}, log, /*search_path=*/true);
        if (pid_ <= 0) throw std::runtime_error("cannot start roscore (is ros-core installed?)");
        // Ready once the master's XML-RPC port takes connections.
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (!accepts(port_)) {
            if (std::chrono::steady_clock::now() > until) throw std::runtime_error("roscore did not start: see " + log);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
    ~RosMaster() {
        if (pid_ <= 0) return;
        kill(-pid_, SIGINT);
        for (int i = 0; i < 100; ++i) {
            if (waitpid(pid_, nullptr, WNOHANG) == pid_) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        kill(-pid_, SIGKILL);
        waitpid(pid_, nullptr, WNOHANG);
    }
    RosMaster(const RosMaster&) = delete;
    RosMaster& operator=(const RosMaster&) = delete;

    const std::string& uri() const { return uri_; }

private:
    static int free_port() {
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET, a.sin_addr.s_addr = htonl(INADDR_LOOPBACK), a.sin_port = 0;
        socklen_t n = sizeof(a);
        if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 || getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) {
            close(fd);
            throw std::runtime_error("no free loopback port");
        }
        close(fd);
        return ntohs(a.sin_port);
    }
    static bool accepts(int port) {
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET, a.sin_addr.s_addr = htonl(INADDR_LOOPBACK), a.sin_port = htons(port);
        const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
        close(fd);
        return ok;
    }
    int port_ = 0;
    std::filesystem::path home_;
    std::string uri_;
    pid_t pid_ = -1;
};

/// This process's master, started on first use.
inline RosMaster& ros_master() {
    static RosMaster master;
    return master;
}

/// A station process in its own process group, stopped with SIGINT (then SIGKILL) when this goes.
class StationProcess {
public:
    StationProcess(std::vector<std::string> args, const std::filesystem::path& log)
        : pid_(spawn_in_own_group(NBV_STATION_EXE, std::move(args), log, /*search_path=*/false)) {}
    /// Any `exe ARGS...` (found on PATH) the same way, e.g. `ip netns exec NS env ... station ...`.
    StationProcess(const std::string& exe, std::vector<std::string> args, const std::filesystem::path& log)
        : pid_(spawn_in_own_group(exe, std::move(args), log, /*search_path=*/true)) {}
    ~StationProcess() { stop(); }
    StationProcess(const StationProcess&) = delete;
    StationProcess& operator=(const StationProcess&) = delete;
    bool started() const { return pid_ > 0; }
    /// Waits up to `s` for it to end by itself; its exit status (-1: it did not, or was killed).
    int wait_exit(double s) {
        for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(s);
             pid_ > 0 && std::chrono::steady_clock::now() < until;) {
            int status = 0;
            if (waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                return status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return pid_ > 0 ? -1 : status_;
    }
    /// Stops it (SIGINT, then SIGKILL after 5 s); its exit status (-1: killed or never started).
    int stop() {
        if (pid_ <= 0) return status_;
        kill(pid_, SIGINT);
        int s = 0;
        for (int i = 0; i < 100; ++i) {
            if (waitpid(pid_, &s, WNOHANG) == pid_) {
                pid_ = -1;
                return status_ = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        kill(-pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
        return status_ = -1;
    }

private:
    pid_t pid_ = -1;
    int status_ = -1;
};

}  // namespace nbv::testing
