// A whole mission over ROS against the same mission in-process: `station explore --ros` on
// `station sim-robot --ros` (two processes, one master) explores the two-room world to Finished
// with the in-process acceptance: as complete (within a point), no point beyond 10 cm, the door
// used, no motion refused. Both evaluated by `station evaluate` against the world; their wall
// and mission times printed (docs/PERFORMANCE.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ros_master.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;

struct Explored {
    nlohmann::json summary, evaluation;
    double wall_s = 0.0;
};

Explored explore_and_evaluate(const std::string& how, const fs::path& session) {
    Explored e;
    const auto began = std::chrono::steady_clock::now();
    const testing::CliRun run = testing::station("explore " + how + " --start 2,2,0 --out " + session.string());
    e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    EXPECT_EQ(run.exit_code, 0) << how << "\n" << run.output;  // Finished
    e.summary = nlohmann::json::parse(std::ifstream(session / "summary.json"));
    const testing::CliRun evaluated =
        testing::station("evaluate " + session.string() + " --world " + testing::two_rooms_world_file().string(), false);
    EXPECT_EQ(evaluated.exit_code, 0) << evaluated.output;
    e.evaluation = nlohmann::json::parse(evaluated.output);
    return e;
}

int doors_used(const nlohmann::json& summary) {
    int used = 0;
    for (const nlohmann::json& d : summary["doors"]) used += d["used"].get<bool>();
    return used;
}

TEST(StationRosMission, TheTwoRoomsExploredOverRosAsInProcess) {
    const fs::path dir = testing::temp_dir("ros-mission");
    const Explored local = explore_and_evaluate("--world " + testing::two_rooms_world_file().string(), dir / "local");

    testing::ros_master();
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const Explored ros = explore_and_evaluate("--ros", dir / "ros");

    const auto line = [](const char* what, const Explored& e) {
        std::printf("%s: %d images, %.1f%% complete, %.2f%% beyond 10 cm, %d door(s) used, %.1f s of mission time, %.1f s wall\n",
                    what, e.summary["scans"].get<int>(), 100 * e.evaluation["completeness"].get<double>(),
                    100 * e.evaluation["accuracy"]["share_beyond"].get<double>(), doors_used(e.summary),
                    e.summary["mission_time_s"].get<double>(), e.wall_s);
    };
    line("in-process", local);
    line("over ROS", ros);
    EXPECT_TRUE(ros.summary["finished"].get<bool>());
    EXPECT_GE(ros.evaluation["completeness"].get<double>(), local.evaluation["completeness"].get<double>() - 0.01);
    EXPECT_GE(ros.evaluation["completeness"].get<double>(), 0.97);
    EXPECT_LE(ros.evaluation["accuracy"]["share_beyond"].get<double>(), 0.01);
    EXPECT_EQ(doors_used(ros.summary), doors_used(local.summary));
    EXPECT_GE(doors_used(ros.summary), 1);
    EXPECT_EQ(ros.summary["refused_motions"].get<int>(), 0);
    EXPECT_EQ(ros.summary["registered_scans"].get<int>(), ros.summary["scans"].get<int>());
}

}  // namespace
}  // namespace nbv
