// `station register` and `station replay` on the real data, as a user runs them.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace {

using nbv::testing::CliRun;
using nbv::testing::station;

const std::string kData = nbv::testing::shared_data_dir().string();

TEST(StationRegister, PrintsTheResultAsJson) {
    const CliRun run = station("register " + kData + "/pcl_room/room_scan1.pcd " + kData +
                                   "/pcl_room/room_scan2.pcd --init 1.79387,0.720047,0,0,0,39.7121",
                               false);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json result = nlohmann::json::parse(run.output);
    EXPECT_TRUE(result["accepted"].get<bool>());
    EXPECT_EQ(result["rejection"], "none");
    ASSERT_EQ(result["T_target_source"].size(), 16u);
    // About 0.69 rad about +Z (entry (0,0) = cos), as PCL ICP finds too (see PERFORMANCE.md).
    EXPECT_NEAR(result["T_target_source"][0].get<double>(), std::cos(0.69), 0.03);
    EXPECT_GT(result["iterations"].get<int>(), 0);
    EXPECT_GT(result["rms_m"].get<double>(), 0.0);
    EXPECT_GT(result["time_s"].get<double>(), 0.0);
}

TEST(StationRegister, ARejectedResultExitsWith1AndSaysWhyInTypedForm) {
    // The bunny (15 cm) in the default pyramid's 0.4 m voxels: nothing to converge on.
    const CliRun run = station("register " + kData + "/pcl_bunny/bun4.pcd " + kData + "/pcl_bunny/bun0.pcd", false);
    ASSERT_EQ(run.exit_code, 1) << run.output;
    const nlohmann::json result = nlohmann::json::parse(run.output);
    EXPECT_FALSE(result["accepted"].get<bool>());
    EXPECT_EQ(result["rejection"], "not_converged");
    EXPECT_NE(result["failure"].get<std::string>().find("did not converge"), std::string::npos);
}

TEST(StationRegister, BadFilesAndOptionsExitWith2) {
    const auto dir = nbv::testing::temp_dir("cli_register");
    std::ofstream(dir / "broken.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                         "WIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n";
    std::ofstream(dir / "scan.xyz") << "1 2 3\n";
    const std::string room = kData + "/pcl_room/room_scan1.pcd";
    struct Case {
        std::string args, expected;
    };
    const std::vector<Case> cases = {
        {"register " + room + " " + (dir / "broken.pcd").string(), "broken.pcd:8: truncated: 1 of 2 points"},
        {"register " + room + " " + (dir / "scan.xyz").string(), "unknown extension '.xyz'"},
        {"register " + room + " " + room + " --init 1,2,3", "--init: expected 6"},
        {"register " + room + " " + room + " --voxels 0.1,-1", "--voxels: sizes must be positive"},
        {"register " + room + " " + room + " --max-rms-noise 0", "--max-rms-noise must be positive"},
        {"register " + room + " " + room + " --weighting uniform", "--weighting"},
        {"register " + room + " " + (dir / "none.pcd").string(), "none.pcd"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args);
        const CliRun run = station(c.args);
        EXPECT_EQ(run.exit_code, 2) << run.output;
        EXPECT_NE(run.output.find(c.expected), std::string::npos) << run.output;
    }
}

TEST(StationReplay, CorridorSessionWithCorrectedPosesAndModel) {
    const auto out = nbv::testing::temp_dir("cli_replay") / "session";
    const std::string args = "replay " + kData + "/3dtk_corridor --format 3dtk --out " + out.string();
    const CliRun run = station(args);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("registered 3 of 3 scans"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("scan 3/3 scan002: registered"), std::string::npos) << run.output;
    std::ifstream in(out / "poses.json");
    const nlohmann::json poses = nlohmann::json::parse(in);
    ASSERT_EQ(poses["scans"].size(), 3u);
    EXPECT_EQ(poses["scans"][1]["name"], "scan001");
    // scan001 lies about 1.57 m down the corridor (x in our frame, row-major entry 3).
    EXPECT_NEAR(poses["scans"][1]["T_map_scan"][3].get<double>(), 1.57, 0.05);
    EXPECT_GT(std::filesystem::file_size(out / "model.ply"), 100000u);

    // A second replay into the same session refuses to overwrite it, and leaves it as it was.
    const std::string saved = nbv::testing::read_file(out / "poses.json");
    const CliRun again = station(args);
    EXPECT_EQ(again.exit_code, 2);
    EXPECT_NE(again.output.find("already holds a session"), std::string::npos) << again.output;
    EXPECT_EQ(nbv::testing::read_file(out / "poses.json"), saved);
}

// A scan or pose in the folder that is no regular file: exit 2 naming it (before: a filesystem_error
// for a loop of symbolic links, exit 1; a FIFO as a pose waited for ever).
TEST(StationReplay, AScanOrPoseThatIsNoFileExitsWith2NamingIt) {
    const auto dir = nbv::testing::temp_dir("cli_replay_special");
    std::filesystem::copy(kData + "/3dtk_corridor", dir / "loop");
    std::filesystem::create_symlink("scan009.3d", dir / "loop" / "scan009.3d");
    CliRun run = station("replay " + (dir / "loop").string() + " --format 3dtk --out " + (dir / "s1").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("scan009.3d: cannot open the file: a loop of symbolic links"), std::string::npos) << run.output;
    std::filesystem::copy(kData + "/3dtk_corridor", dir / "fifo");
    std::filesystem::remove(dir / "fifo" / "scan001.pose");
    ASSERT_EQ(::mkfifo((dir / "fifo" / "scan001.pose").c_str(), 0600), 0);
    run = station("replay " + (dir / "fifo").string() + " --format 3dtk --out " + (dir / "s2").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("scan001.pose: not a regular file"), std::string::npos) << run.output;
}

TEST(StationReplay, UsesPosesJsonInTheFolderAndRejectsAWrongFormat) {
    const auto dir = nbv::testing::temp_dir("cli_replay_json");
    std::filesystem::copy(kData + "/pcl_room/room_scan1.pcd", dir / "a.pcd");
    std::filesystem::copy(kData + "/pcl_room/room_scan2.pcd", dir / "b.pcd");
    const double c = std::cos(0.6931), s = std::sin(0.6931);
    std::ofstream(dir / "poses.json")
        << "{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]},"
        << "{\"name\": \"b\", \"T_map_scan\": [" << c << "," << -s << ",0,1.79387, " << s << "," << c
        << ",0,0.720047, 0,0,1,0, 0,0,0,1]}]}";
    const auto out = dir / "session";
    const CliRun run = station("replay " + dir.string() + " --format pcd --out " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("initial poses from"), std::string::npos) << run.output;
    const CliRun wrong = station("replay " + dir.string() + " --format ply --out " + (dir / "s2").string());
    EXPECT_EQ(wrong.exit_code, 2);
    EXPECT_NE(wrong.output.find("no .ply files"), std::string::npos) << wrong.output;
}

}  // namespace

namespace {

TEST(StationRegister, HelpExplainsEveryOption) {
    for (const std::string command : {"register", "replay"}) {
        const CliRun run = station(command + " --help");
        EXPECT_EQ(run.exit_code, 0);
        std::vector<std::string> options = {"--voxels", "--normal-radius", "--max-rms-noise", "--min-overlap",
                                            "--metric", "--weighting", "--search-factor", "--kernel",
                                            "--max-iterations", "--inlier-distance", "--geometry-only"};
        if (command == "register") options.push_back("--init");
        else for (const char* o : {"--format", "--out", "--loop-closing", "--loop-distance",
                                   "--loop-gap", "--overlap-distance", "--overwrite"}) options.push_back(o);
        for (const auto& option : options) EXPECT_NE(run.output.find(option), std::string::npos) << command << " " << option;
    }
}

}  // namespace
