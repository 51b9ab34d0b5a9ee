// The web station as a user starts it: `station explore --web` and `station review --web` in a
// process of their own, found through the address and token they print; Ctrl-C (SIGINT) and
// SIGTERM end them cleanly with the session written; bad addresses give exit code 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <fstream>
#include <regex>

#include "live_station.hpp"
#include "station_runner.hpp"

extern char** environ;

namespace nbv::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// `station ARGS` running, with its stdout read until it says where it serves.
class StationProcess {
public:
    explicit StationProcess(const std::vector<std::string>& args) {
        int out[2];
        if (pipe(out) != 0) throw std::runtime_error("pipe");
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
        posix_spawn_file_actions_addclose(&actions, out[0]);
        std::vector<std::string> all = {NBV_STATION_EXE};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (std::string& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        if (posix_spawn(&pid_, NBV_STATION_EXE, &actions, nullptr, argv.data(), environ) != 0) throw std::runtime_error("spawn");
        posix_spawn_file_actions_destroy(&actions);
        close(out[1]);
        stdout_ = fdopen(out[0], "r");
    }
    ~StationProcess() {
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
        if (stdout_) fclose(stdout_);
    }
    /// Reads stdout up to the line "token: ..."; false if the program ended first.
    bool wait_until_serving() {
        char line[512];
        while (fgets(line, sizeof line, stdout_)) {
            output_ += line;
            std::smatch m;
            const std::string l = line;
            if (std::regex_search(l, m, std::regex("http://127\\.0\\.0\\.1:(\\d+)/"))) port_ = std::stoi(m[1]);
            if (l.rfind("token: ", 0) == 0) {
                token_ = l.substr(7, l.find_last_not_of("\r\n") - 6);
                return port_ > 0;
            }
        }
        return false;
    }
    /// Sends the signal and waits for the exit code (the rest of stdout is kept).
    int stop_with(int signal) {
        kill(pid_, signal);
        return wait_for_exit();
    }
    int wait_for_exit() {
        char line[512];
        while (fgets(line, sizeof line, stdout_)) output_ += line;
        int status = 0;
        waitpid(pid_, &status, 0);
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    int port() const { return port_; }
    const std::string& token() const { return token_; }
    const std::string& output() const { return output_; }

private:
    pid_t pid_ = -1;
    FILE* stdout_ = nullptr;
    int port_ = 0;
    std::string token_, output_;
};

json read_json(const fs::path& file) {
    std::ifstream in(file);
    return json::parse(in);
}

const std::string kWorld = std::string(NBV_TEST_DATA_DIR) + "/worlds/two_rooms.obj";

TEST(WebCli, ReviewServesASessionUntilSigterm) {
    StationProcess p({"review", NBV_TEST_SESSION_DIR, "--web", "127.0.0.1:0"});
    ASSERT_TRUE(p.wait_until_serving()) << p.output();
    ApiClient api(p.port(), p.token());
    const json s = api.state();
    EXPECT_EQ(s["station"], "review");
    EXPECT_EQ(s["scans"], 3);
    EXPECT_EQ(api.post("/api/approve").status, 409);
    EXPECT_EQ(p.stop_with(SIGTERM), 0) << p.output();
}

// The station answers to the names it is given with --web-name, besides its own and IP
// addresses; any other Host gets 421 (DNS rebinding). A malformed name exits 2.
TEST(WebCli, TheStationAnswersToTheNamesItIsGiven) {
    StationProcess p({"review", NBV_TEST_SESSION_DIR, "--web", "127.0.0.1:0", "--web-name", "robot.lab.example"});
    ASSERT_TRUE(p.wait_until_serving()) << p.output();
    httplib::Client client("127.0.0.1", p.port());
    const auto named = client.Get("/api/state", httplib::Headers{{"Host", "robot.lab.example:" + std::to_string(p.port())}});
    ASSERT_TRUE(named);
    EXPECT_EQ(named->status, 200);
    const auto other = client.Get("/api/state", httplib::Headers{{"Host", "other.lab.example"}});
    ASSERT_TRUE(other);
    EXPECT_EQ(other->status, 421);
    EXPECT_EQ(p.stop_with(SIGTERM), 0) << p.output();
    const auto bad = station("review " + std::string(NBV_TEST_SESSION_DIR) + " --web 127.0.0.1:0 --web-name http://robot");
    EXPECT_EQ(bad.exit_code, 2) << bad.output;
    EXPECT_NE(bad.output.find("--web-name 'http://robot'"), std::string::npos) << bad.output;
}

TEST(WebCli, CtrlCEndsASupervisedExplorationAndTheSessionIsWritten) {
    const fs::path session = temp_dir("web_cli_sigint") / "session";
    StationProcess p({"explore", "--world", kWorld, "--start", "2,2,0", "--web", "127.0.0.1:0", "--out", session.string()});
    ASSERT_TRUE(p.wait_until_serving()) << p.output();
    EXPECT_EQ(p.token().size(), 32u);
    ApiClient api(p.port(), p.token());
    ASSERT_TRUE(api.wait_for_pending());
    ASSERT_EQ(api.post("/api/approve").status, 200);
    ASSERT_TRUE(api.wait_for_pending());
    EXPECT_EQ(p.stop_with(SIGINT), 1) << p.output();  // stopped, not finished
    const json summary = read_json(session / "summary.json");
    EXPECT_EQ(summary["end_reason"], "the station was shut down");
    EXPECT_EQ(summary["scans"], 1);
    EXPECT_TRUE(fs::exists(session / "images" / "scan000.ply"));
    EXPECT_FALSE(fs::exists(session.string() + ".partial"));
}

// In real time (--sim-pace 1: a 10 s image takes 10 s), the operator's stop cuts the image under
// way short: the mission ends Stopped with the image discarded, well within its 10 s of mission
// time, and the session is written. Prints the wall time from the stop to the exit.
TEST(WebCli, TheOperatorsStopCutsARealTimeImageShort) {
    const fs::path session = temp_dir("web_cli_stop") / "session";
    StationProcess p({"explore", "--world", kWorld, "--start", "2,2,0", "--web", "127.0.0.1:0", "--auto",
                      "--exit-when-done", "--sim-pace", "1", "--out", session.string()});
    ASSERT_TRUE(p.wait_until_serving()) << p.output();
    ApiClient api(p.port(), p.token());
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the first image is under way
    const auto stopped = std::chrono::steady_clock::now();
    ASSERT_EQ(api.post("/api/stop").status, 200);
    EXPECT_EQ(p.wait_for_exit(), 1) << p.output();  // stopped
    std::printf("from the stop to the exit: %.0f ms\n",
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - stopped).count());
    const json summary = read_json(session / "summary.json");
    EXPECT_EQ(summary["end"], "stopped");
    EXPECT_NE(summary["end_reason"].get<std::string>().find("stopped by the operator"), std::string::npos) << summary["end_reason"];
    EXPECT_NE(summary["end_reason"].get<std::string>().find("discarded"), std::string::npos) << summary["end_reason"];
    EXPECT_EQ(summary["scans"], 0);
    EXPECT_LT(summary["mission_time_s"].get<double>(), 10.0);  // the image was cut short
}

TEST(WebCli, AutoApprovesAndExitsWhenDone) {
    const fs::path session = temp_dir("web_cli_auto") / "session";
    StationProcess p({"explore", "--world", kWorld, "--start", "2,2,0", "--web", "127.0.0.1:0", "--auto",
                      "--exit-when-done", "--max-scans", "3", "--out", session.string()});
    ASSERT_TRUE(p.wait_until_serving()) << p.output();
    EXPECT_EQ(p.wait_for_exit(), 3) << p.output();  // the image limit
    const json summary = read_json(session / "summary.json");
    EXPECT_EQ(summary["scans"], 3);
    EXPECT_EQ(summary["end"], "image_limit");
    EXPECT_EQ(summary["end_reason"], "the image limit (3) is reached");
}

TEST(WebCli, BadAddressesAreRefusedWithExitCode2) {
    const fs::path dir = temp_dir("web_cli_bad");
    auto run = station("explore --world " + kWorld + " --web localhost --out " + (dir / "a").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("--web"), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(dir / "a"));

    // A port already taken: the message says so, and nothing is left behind.
    httplib::Server taken;
    const int port = taken.bind_to_any_port("127.0.0.1");
    ASSERT_GT(port, 0);
    run = station("explore --world " + kWorld + " --start 2,2,0 --web 127.0.0.1:" + std::to_string(port) + " --out " +
                  (dir / "b").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("cannot serve on 127.0.0.1:" + std::to_string(port)), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(dir / "b"));
    EXPECT_FALSE(fs::exists(dir / "b.partial"));

    run = station("review " + std::string(NBV_TEST_SESSION_DIR) + " --web 127.0.0.1:99999");
    EXPECT_EQ(run.exit_code, 2) << run.output;
    run = station("review " + std::string(NBV_TEST_SESSION_DIR));
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("--out is required"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace nbv::testing
