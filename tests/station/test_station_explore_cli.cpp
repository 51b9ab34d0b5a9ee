// `station explore`, `export` and `evaluate` as a user runs them: a short exploration writes a
// complete session, which export and evaluate read; bad input gets exit code 2 and a message
// naming the problem, and an existing session is never overwritten without --force.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::station;

nlohmann::json read_json(const fs::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
}

TEST(StationExplore, WritesASessionThatExportAndEvaluateRead) {
    const fs::path dir = testing::temp_dir("explore_cli");
    const fs::path session = dir / "session";
    const auto run = station("explore --max-scans 4 --out " + session.string());
    // Stopped by the image limit: exit 3, a complete session all the same.
    EXPECT_EQ(run.exit_code, 3) << run.output;
    EXPECT_NE(run.output.find("the image limit (4) is reached"), std::string::npos) << run.output;
    for (const char* file : {"poses.json", "grid.png", "grid.yaml", "summary.json", "truth.json",
                             "images/scan000.ply", "images/scan003.ply"}) {
        EXPECT_TRUE(fs::exists(session / file)) << file;
    }
    EXPECT_FALSE(fs::exists(dir / "session.partial"));
    const nlohmann::json summary = read_json(session / "summary.json");
    EXPECT_EQ(summary["scans"], 4);
    EXPECT_FALSE(summary["finished"].get<bool>());
    EXPECT_EQ(summary["end"], "image_limit");
    // Stopped early: unknown space is left, some of it within the robot's reach.
    EXPECT_GT(summary["remaining"]["frontiers"].get<int>(), 0);
    EXPECT_GT(summary["remaining"]["reachable_frontier_m"].get<double>(), 0.0);
    EXPECT_NE(run.output.find("unknown space left: "), std::string::npos) << run.output;
    for (const char* key : {"path_length_m", "mission_time_s", "compute_time_s", "rooms", "doors", "log"}) {
        EXPECT_TRUE(summary.contains(key)) << key;
    }
    EXPECT_EQ(summary["rooms"].size(), 1u);
    EXPECT_EQ(summary["rooms"][0]["kind"], "room");
    EXPECT_EQ(summary["log"][0]["mode"], "MakeFirstScan");
    // Each proposal keeps the path it sent the robot along, from where the robot stood; the
    // fourth image is a view 1-2 m away, reached on such a path.
    int driven = 0;
    for (const auto& e : summary["log"]) {
        if (e["event"] != "proposal") continue;
        ASSERT_TRUE(e.contains("waypoints")) << e.dump();
        ASSERT_GE(e["waypoints"].size(), 1u) << e.dump();
        driven += e["waypoints"].size() >= 2;
    }
    EXPECT_GE(driven, 1);
    EXPECT_NE(testing::read_file(session / "grid.yaml").find("resolution: 0.05"), std::string::npos);

    const auto exported = station("export " + session.string() + " --format ply --out " + (dir / "model.ply").string());
    EXPECT_EQ(exported.exit_code, 0) << exported.output;
    EXPECT_GT(fs::file_size(dir / "model.ply"), 100000u);

    const auto evaluated = station("evaluate " + session.string() + " --rays 1000", false);
    ASSERT_EQ(evaluated.exit_code, 0) << evaluated.output;
    const nlohmann::json e = nlohmann::json::parse(evaluated.output);
    EXPECT_GT(e["completeness"].get<double>(), 0.1);  // one room of four
    EXPECT_LT(e["completeness"].get<double>(), 0.6);
    EXPECT_LT(e["accuracy"]["share_beyond"].get<double>(), 0.01);
    // Each image's pose against the simulator's truth: four images in one room stay within 5 cm.
    ASSERT_EQ(e["pose_error"]["images"].size(), 4u);
    EXPECT_EQ(e["pose_error"]["images"][0]["position_m"].get<double>(), 0.0);  // the start is the map frame
    EXPECT_LT(e["pose_error"]["max_m"].get<double>(), 0.05);
    EXPECT_LE(e["pose_error"]["median_m"].get<double>(), e["pose_error"]["max_m"].get<double>());
    // The session's images registered again from guesses drawn from their odometry bounds,
    // against the images before them at their true poses: in one room all three are accepted
    // and right; a CSV row each.
    const fs::path csv = dir / "reregister.csv";
    const auto again_registered = station("reregister " + session.string() + " --csv " + csv.string());
    ASSERT_EQ(again_registered.exit_code, 0) << again_registered.output;
    EXPECT_NE(again_registered.output.find("3 registrations: 3 accepted (0 of them beyond 10 cm or 1.0 deg)"),
              std::string::npos)
        << again_registered.output;
    const std::string rows = testing::read_file(csv);
    EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 4) << rows;
    EXPECT_NE(rows.find(session.string() + ",scan003,"), std::string::npos) << rows;
    // From the mission's own guesses against the mission's own model: its registrations again,
    // each within a centimetre and a tenth of a degree of the pose the mission ended with.
    const auto as_mission = station("reregister --from-mission " + session.string() + " --csv " + csv.string());
    ASSERT_EQ(as_mission.exit_code, 0) << as_mission.output;
    EXPECT_NE(as_mission.output.find("3 registrations: 3 accepted"), std::string::npos) << as_mission.output;
    std::istringstream lines(testing::read_file(csv));
    std::string line;
    std::getline(lines, line);
    EXPECT_NE(line.find(",from_mission_m,from_mission_deg"), std::string::npos) << line;
    int compared = 0;
    while (std::getline(lines, line)) {
        std::vector<std::string> cells;
        std::istringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
        ASSERT_EQ(cells.size(), 11u) << line;
        EXPECT_LT(std::stod(cells[9]), 0.01) << line;
        EXPECT_LT(std::stod(cells[10]), 0.1) << line;
        ++compared;
    }
    EXPECT_EQ(compared, 3);
    // Those guesses are the mission's, not drawn: another seed gives the same rows (and, without
    // --from-mission, other ones).
    const std::string mission_rows = testing::read_file(csv);
    ASSERT_EQ(station("reregister --from-mission --seed 2 " + session.string() + " --csv " + csv.string()).exit_code, 0);
    EXPECT_EQ(testing::read_file(csv), mission_rows);
    ASSERT_EQ(station("reregister --seed 2 " + session.string() + " --csv " + csv.string()).exit_code, 0);
    EXPECT_NE(testing::read_file(csv), rows);
    fs::rename(session / "resume.json", dir / "resume.json");
    const auto no_checkpoint = station("reregister " + session.string());
    EXPECT_EQ(no_checkpoint.exit_code, 2);
    EXPECT_NE(no_checkpoint.output.find("resume.json' is missing"), std::string::npos) << no_checkpoint.output;
    fs::rename(dir / "resume.json", session / "resume.json");
    // A truth moved 0.3 m along x for the last image shows as that image's error.
    nlohmann::json truth = read_json(session / "truth.json");
    truth["images"][3]["x"] = truth["images"][3]["x"].get<double>() + 0.3;
    std::ofstream(session / "truth.json") << truth.dump();
    const auto moved = station("evaluate " + session.string() + " --rays 200", false);
    ASSERT_EQ(moved.exit_code, 0) << moved.output;
    const nlohmann::json m = nlohmann::json::parse(moved.output)["pose_error"];
    EXPECT_EQ(m["worst"], "scan003");
    EXPECT_NEAR(m["max_m"].get<double>(), 0.3, 0.05);
    std::ofstream(session / "truth.json") << "{\"format\": \"nbv-simulator-truth\", \"images\": [{\"x\": 1}]}";
    const auto broken = station("evaluate " + session.string() + " --rays 200");
    EXPECT_EQ(broken.exit_code, 2);
    EXPECT_NE(broken.output.find("truth.json"), std::string::npos) << broken.output;
    const auto no_truth = station("reregister " + session.string());
    EXPECT_EQ(no_truth.exit_code, 2);
    EXPECT_NE(no_truth.output.find("truth.json"), std::string::npos) << no_truth.output;

    // Never overwritten without --force.
    const auto again = station("explore --max-scans 1 --out " + session.string());
    EXPECT_EQ(again.exit_code, 2);
    EXPECT_NE(again.output.find("already holds a session; use --force"), std::string::npos) << again.output;
    EXPECT_EQ(read_json(session / "summary.json")["scans"], 4);
    const auto forced = station("explore --max-scans 1 --force --out " + session.string());
    EXPECT_EQ(forced.exit_code, 3) << forced.output;
    EXPECT_EQ(read_json(session / "summary.json")["scans"], 1);
}

// Ctrl-C (SIGINT) during a real-time image (--sim-pace 1) ends the mission at once, the image
// discarded, and writes the session: exit 1 (stopped), well within the image's 10 s. The stopped
// session then resumes to Finished.
TEST(StationExplore, CtrlCCutsARealTimeImageShortAndTheStoppedSessionResumes) {
    const fs::path session = testing::temp_dir("explore_sigint") / "session";
    const fs::path world = testing::two_rooms_world_file();
    const pid_t pid = testing::spawn_station({"explore", "--world", world.string(), "--sim-pace", "1", "--out", session.string()});
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // the world loaded, the first image under way
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const nlohmann::json summary = read_json(session / "summary.json");
    EXPECT_EQ(summary["end"], "stopped");
    EXPECT_NE(summary["end_reason"].get<std::string>().find("interrupted by a signal"), std::string::npos)
        << summary["end_reason"];
    EXPECT_LT(summary["mission_time_s"].get<double>(), 10.0);
    const auto resumed = station("explore --resume " + session.string());
    EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
    EXPECT_TRUE(read_json(session / "summary.json")["finished"].get<bool>());
}

TEST(StationExplore, BadInputIsNamedWithExitCode2) {
    const fs::path dir = testing::temp_dir("explore_cli_bad");
    const auto planner = station("explore --planner greedy --out " + (dir / "s").string());
    EXPECT_EQ(planner.exit_code, 2);
    EXPECT_NE(planner.output.find("--planner"), std::string::npos) << planner.output;

    const auto wall = station("explore --start 6.05,4,0 --out " + (dir / "s").string());
    EXPECT_EQ(wall.exit_code, 2);
    EXPECT_NE(wall.output.find("--start"), std::string::npos) << wall.output;
    EXPECT_FALSE(fs::exists(dir / "s")) << "nothing is left behind";
    EXPECT_FALSE(fs::exists(dir / "s.partial"));

    const auto outside = station("explore --start 40,40,0 --out " + (dir / "s").string());
    EXPECT_EQ(outside.exit_code, 2);

    // --record records a ROS robot's session only.
    const auto record = station("explore --record " + (dir / "s.bag").string() + " --out " + (dir / "s").string());
    EXPECT_EQ(record.exit_code, 2);
    EXPECT_NE(record.output.find("--record records a ROS robot's session"), std::string::npos) << record.output;
    EXPECT_FALSE(fs::exists(dir / "s.bag"));
    const auto ros_base = station("explore --ros-base goals --out " + (dir / "s").string());
    EXPECT_EQ(ros_base.exit_code, 2);
    EXPECT_NE(ros_base.output.find("--ros-base drives a ROS robot's base"), std::string::npos) << ros_base.output;
    EXPECT_EQ(station("explore --ros --ros-base teleport --out " + (dir / "s").string()).exit_code, 2);
    const auto rosi_angle = station("explore --ros-rosi-angle tf --out " + (dir / "s").string());
    EXPECT_EQ(rosi_angle.exit_code, 2);
    EXPECT_NE(rosi_angle.output.find("--ros-rosi-angle reads a ROS robot's RoSi"), std::string::npos) << rosi_angle.output;
    const auto cloud = station("explore --ros --ros-cloud cloud --ros-rosi-angle tf --out " + (dir / "s").string());
    EXPECT_EQ(cloud.exit_code, 2);
    EXPECT_NE(cloud.output.find("--ros-cloud takes the images from sweeps: not with --ros-rosi-angle"), std::string::npos)
        << cloud.output;

    const auto missing = station("explore --out " + (dir / "no/such/folder").string());
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.output.find("does not exist"), std::string::npos) << missing.output;

    fs::create_directories(dir / "other");
    std::ofstream(dir / "other" / "notes.txt") << "keep me";
    const auto other = station("explore --force --out " + (dir / "other").string());
    EXPECT_EQ(other.exit_code, 2);
    EXPECT_NE(other.output.find("other files"), std::string::npos) << other.output;
    EXPECT_TRUE(fs::exists(dir / "other" / "notes.txt"));

    const auto no_session = station("export " + (dir / "other").string() + " --out " + (dir / "m.ply").string());
    EXPECT_EQ(no_session.exit_code, 2);
    EXPECT_NE(no_session.output.find("not a session"), std::string::npos) << no_session.output;
    const auto format = station("export " + (dir / "other").string() + " --format obj --out " + (dir / "m.obj").string());
    EXPECT_EQ(format.exit_code, 2);
}

// --robot: the session records the robot it used, and evaluate measures with it.
TEST(StationExplore, TheRobotFileIsUsedAndRecordedInTheSession) {
    const fs::path dir = testing::temp_dir("explore_cli_robot");
    const fs::path robot = fs::path(NBV_ASSETS_DIR_FOR_TESTS) / "robots" / "rosete-0.8m.yaml";
    const auto run = station("explore --max-scans 1 --robot " + robot.string() + " --out " + (dir / "s").string());
    EXPECT_EQ(run.exit_code, 3) << run.output;
    EXPECT_NE(run.output.find("robot 'rosete-0.8m'"), std::string::npos) << run.output;
    EXPECT_EQ(read_json(dir / "s" / "summary.json")["robot"], "rosete-0.8m");
    EXPECT_NE(testing::read_file(dir / "s" / "robot.yaml").find("footprint_radius_m: 0.4\n"), std::string::npos);
    const auto evaluated = station("evaluate " + (dir / "s").string() + " --rays 200");
    ASSERT_EQ(evaluated.exit_code, 0) << evaluated.output;

    std::ofstream(dir / "bad.yaml") << "footprint_radius_m: 0.3\nheigth_m: 1.2\n";
    const auto bad = station("explore --robot " + (dir / "bad.yaml").string() + " --out " + (dir / "t").string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("'heigth_m' is not a robot file key"), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(dir / "t"));
    const auto missing = station("scan --pose 3,1,0 --robot /no/such.yaml --out " + (dir / "scan.ply").string());
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.output.find("--robot"), std::string::npos) << missing.output;
}

TEST(StationExplore, HelpExplainsEveryOption) {
    const auto help = station("explore --help");
    EXPECT_EQ(help.exit_code, 0);
    for (const char* option : {"--world", "--start", "--planner", "--seed", "--max-scans", "--max-mission-time", "--ring-images",
                               "--loop-closing", "--out", "--force", "--robot", "--floor-z"}) {
        EXPECT_NE(help.output.find(option), std::string::npos) << option;
    }
}

}  // namespace
}  // namespace nbv
