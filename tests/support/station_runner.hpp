#pragma once
// Runs the station program as a user does (NBV_STATION_EXE), capturing output and exit code.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace nbv::testing {

struct CliRun {
    int exit_code = -1;
    std::string output;  ///< stdout and stderr
};

/// Runs a shell command line, capturing its stdout (and what it sends there).
inline CliRun run_shell(const std::string& command) {
    CliRun run;
    FILE* pipe = ::popen(command.c_str(), "r");
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
    const int status = ::pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

/// Runs `station ARGS`; `environment` (e.g. "NAME=value") is set for that run only.
inline CliRun station(const std::string& args, bool with_stderr = true, const std::string& environment = "") {
    return run_shell((environment.empty() ? "" : "env " + environment + " ") + std::string(NBV_STATION_EXE) + " " + args +
                     (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

/// Starts `station ARGS...` in the background, its output thrown away; returns its pid (-1 where
/// it could not start).
inline pid_t spawn_station(std::vector<std::string> args) {
    args.insert(args.begin(), NBV_STATION_EXE);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    if (posix_spawn(&pid, NBV_STATION_EXE, &files, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&files);
    return pid;
}

/// Whether the spawned `pid` has ended (reaped); its exit status in `status`.
inline bool station_ended(pid_t pid, int& status) { return waitpid(pid, &status, WNOHANG) == pid; }

/// Runs `station ARGS...` in the background and kills it (SIGKILL) once `ready()` holds and a
/// further `delay_ms`; returns whether it was killed so (not ended by itself first, nor given up
/// on after `give_up_s`, a hang guard).
template <typename Ready>
bool spawn_and_kill_when(std::vector<std::string> args, Ready ready, int delay_ms, int give_up_s = 600) {
    const pid_t pid = spawn_station(std::move(args));
    if (pid <= 0) return false;
    int status = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(give_up_s);
    while (!station_ended(pid, status)) {
        if (ready()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            return WIFSIGNALED(status);
        }
        if (std::chrono::steady_clock::now() > give_up) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return false;
}

}  // namespace nbv::testing
