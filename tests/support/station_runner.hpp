#pragma once
// Runs the station program as a user does (NBV_STATION_EXE), capturing output and exit code.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace nbv::testing {

struct CliRun {
    int exit_code = -1;
    std::string output;  ///< stdout and stderr
};

/// Runs `station ARGS`; `environment` (e.g. "NAME=value") is set for that run only.
inline CliRun station(const std::string& args, bool with_stderr = true, const std::string& environment = "") {
    const std::string command = (environment.empty() ? "" : "env " + environment + " ") + std::string(NBV_STATION_EXE) +
                                " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
    CliRun run;
    FILE* pipe = ::popen(command.c_str(), "r");
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
    const int status = ::pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

}  // namespace nbv::testing
