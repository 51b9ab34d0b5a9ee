// The station program as a user runs it: exit codes, messages and files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace {

using nbv::testing::CliRun;
using nbv::testing::station;

class StationCli : public ::testing::Test {
protected:
    void SetUp() override { dir = nbv::testing::temp_dir("cli"); }
    std::filesystem::path dir;
};

TEST_F(StationCli, ScanWritesAPlyInTheBuiltinBuildingAndSummarises) {
    const auto out = dir / "scan.ply";
    const CliRun run = station("scan --pose 3,1,0 --out " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("64800 beams"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("bounds x [-0.10, 14.10]"), std::string::npos) << run.output;
    EXPECT_TRUE(std::filesystem::file_size(out) > 1000000);
}

TEST_F(StationCli, SameSeedSameFileBitForBit) {
    ASSERT_EQ(station("scan --pose 3,1,0 --seed 5 --out " + (dir / "a.pcd").string()).exit_code, 0);
    ASSERT_EQ(station("scan --pose 3,1,0 --seed 5 --out " + (dir / "b.pcd").string()).exit_code, 0);
    ASSERT_EQ(station("scan --pose 3,1,0 --seed 6 --out " + (dir / "c.pcd").string()).exit_code, 0);
    const std::string a = nbv::testing::read_file(dir / "a.pcd");
    EXPECT_EQ(a, nbv::testing::read_file(dir / "b.pcd"));
    EXPECT_NE(a, nbv::testing::read_file(dir / "c.pcd"));
}

TEST_F(StationCli, SensorFrameAndHundredDegreeCone) {
    const CliRun run = station("scan --pose 3,1,0 --cone 100 --frame sensor --out " +
                            (dir / "s.ply").string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("36000 beams"), std::string::npos) << run.output;
}

TEST_F(StationCli, BadInputGivesOneClearLineAndExitCode2) {
    const std::string out = " --out " + (dir / "x.ply").string();
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"scan --pose 3,abc,0" + out, "'abc'"},
        {"scan --pose 3,1" + out, "expected 3"},
        {"scan --pose 0.05,1,0" + out, "obstacle"},
        {"scan --pose 100,100,0" + out, "outside the world"},
        {"scan --pose 3,1,0 --world /no/such/world.obj" + out, "does not exist"},
        {"scan --pose 3,1,0 --cone 90" + out, "cone"},
        {"scan --pose 3,1,0 --scale -2" + out, "scale"},
        {"scan --pose 3,1,0 --out /no/such/folder/x.ply", "does not exist"},
        {"scan --pose 3,1,0 --out " + (dir / "x.txt").string(), "unknown extension"},
        {"scan --out " + (dir / "x.ply").string(), "--pose"},
        {"fly", "subcommand"},
    };
    for (const auto& [args, expected] : cases) {
        const CliRun run = station(args);
        EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.output;
        EXPECT_NE(run.output.find(expected), std::string::npos) << args << "\n" << run.output;
        EXPECT_NE(run.output.find("error"), std::string::npos) << args << "\n" << run.output;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "x.ply"));
}

TEST_F(StationCli, CorruptWorldIsRejected) {
    std::ofstream(dir / "broken.obj") << "v 1 2\nf 1 2 3 4 5\nthis is not obj\n";
    const CliRun run = station("scan --pose 0,0,0 --world " + (dir / "broken.obj").string() +
                            " --out " + (dir / "x.ply").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("broken.obj"), std::string::npos) << run.output;
}

TEST_F(StationCli, AFailedRunLeavesAnExistingOutputAlone) {
    const auto out = dir / "keep.ply";
    std::ofstream(out) << "precious";
    EXPECT_EQ(station("scan --pose 0.05,1,0 --out " + out.string()).exit_code, 2);
    EXPECT_EQ(nbv::testing::read_file(out), "precious");
}

TEST_F(StationCli, HelpExplainsEveryOption) {
    const CliRun run = station("scan --help");
    EXPECT_EQ(run.exit_code, 0);
    for (const char* option : {"--world", "--up", "--scale", "--add-floor", "--ceiling", "--pose",
                               "--seed", "--cone", "--out", "--frame"}) {
        EXPECT_NE(run.output.find(option), std::string::npos) << option;
    }
}

TEST_F(StationCli, FloorPlanWorldWithAddedFloorAndCeiling) {
    const auto world = nbv::testing::shared_data_dir() / "worlds" / "Freiburg52.dae";
    const CliRun run = station("scan --world " + world.string() +
                            " --add-floor --ceiling 2.6 --pose 1,1,0 --out " +
                            (dir / "f.ply").string());
    // The pose may or may not be free in this plan; either way the answer is clear.
    EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 2) << run.output;
    EXPECT_NE(run.output.find("bounds"), std::string::npos) << run.output;
}

}  // namespace
