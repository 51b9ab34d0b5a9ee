// `station suite` as a user runs it: a generated world explored, evaluated and tabulated; a kept
// run is not run again; bad options get exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::station;

std::vector<std::string> lines_of(const fs::path& file) {
    std::ifstream in(file);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

TEST(StationSuite, ExploresEvaluatesAndTabulatesAGeneratedWorld) {
    const fs::path dir = testing::temp_dir("suite_cli");
    const std::string command = "suite --worlds 1 --first-world 24 --seeds 1 --out " + dir.string() +
                                " --explore-args \"--max-scans 3\" --evaluate-args \"--rays 300\"";
    const auto run = station(command);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    for (const char* file : {"worlds/w024/building.obj", "worlds/w024/world.json", "runs/w024-s1/run.json",
                             "runs/w024-s1/evaluation.json", "runs/w024-s1/session/summary.json"}) {
        EXPECT_TRUE(fs::exists(dir / file)) << file;
    }
    const auto csv = lines_of(dir / "suite.csv");
    ASSERT_EQ(csv.size(), 2u);
    // world 24, seed 1, stopped by the image limit after 3 images (explore's exit 3), evaluated.
    EXPECT_EQ(csv[1].rfind("24,1,T,", 0), 0u) << csv[1];
    std::stringstream row(csv[1]);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 16u);
    EXPECT_EQ(cells[5], "3");   // explore_exit
    EXPECT_EQ(cells[6], "0");   // finished
    EXPECT_EQ(cells[8], "3");   // images
    EXPECT_EQ(cells[9], "1");   // stops: one place
    EXPECT_GT(std::stod(cells[15]), 0.02);  // completeness
    // How completeness grew: one figure per image, never falling, the last the whole model's.
    const auto evaluation = nlohmann::json::parse(testing::read_file(dir / "runs/w024-s1/evaluation.json"));
    const auto& growth = evaluation.at("completeness_by_image");
    ASSERT_EQ(growth.size(), 3u) << growth.dump();
    for (std::size_t k = 1; k < growth.size(); ++k) EXPECT_GE(growth[k].get<double>(), growth[k - 1].get<double>());
    EXPECT_NEAR(growth.back().get<double>(), evaluation.at("completeness").get<double>(), 1e-12);
    EXPECT_EQ(csv[0].substr(csv[0].rfind(",stops_to_95,")), ",stops_to_95,unregistered,model_max_pose_m");
    EXPECT_EQ(cells.back(), cells[17]);  // model_max_pose_m: every image registered, as max_pose_m
    const std::string md = testing::read_file(dir / "suite.md");
    EXPECT_NE(md.find("| acceptance (issue 22) |"), std::string::npos) << md;
    EXPECT_NE(md.find("runs Finished >= 95% | 0.0% | no"), std::string::npos) << md;
    // World 24 holds furniture beside a door and is turned: one run in each of those cases.
    EXPECT_NE(md.find("| beside-door | 1 | "), std::string::npos) << md;
    EXPECT_NE(md.find("| turned | 1 | "), std::string::npos) << md;
    EXPECT_EQ(md.find("| slab | "), std::string::npos) << md;

    // Kept runs are not run again.
    const auto written = fs::last_write_time(dir / "runs/w024-s1/run.json");
    const auto again = station(command);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_EQ(fs::last_write_time(dir / "runs/w024-s1/run.json"), written);

    // A malformed run file becomes its row's error, naming the file; the table is still written.
    const fs::path truth = dir / "runs/w024-s1/session/truth.json";
    std::ofstream(truth, std::ios::trunc) << R"({"format": "nbv-simulator-truth", "images": [{"name": 1}]})";
    const auto malformed = station(command);
    EXPECT_EQ(malformed.exit_code, 0) << malformed.output;
    const auto rows = lines_of(dir / "suite.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_NE(rows[1].find("truth.json"), std::string::npos) << rows[1];
}

TEST(StationSuite, BadOptionsAreNamedWithExitCode2) {
    const fs::path dir = testing::temp_dir("suite_cli_bad");
    const auto oracle = station("suite --worlds 1 --oracle /no/such/oracle --out " + dir.string());
    EXPECT_EQ(oracle.exit_code, 2);
    EXPECT_NE(oracle.output.find("--oracle"), std::string::npos) << oracle.output;
    const auto worlds = station("suite --worlds 0 --out " + dir.string());
    EXPECT_EQ(worlds.exit_code, 2);
    const auto help = station("suite --help");
    EXPECT_EQ(help.exit_code, 0);
    for (const char* option : {"--worlds", "--first-world", "--seeds", "--out", "--jobs", "--oracle", "--explore-args",
                               "--evaluate-args", "--rerun", "--robot"}) {
        EXPECT_NE(help.output.find(option), std::string::npos) << option;
    }
}

}  // namespace
}  // namespace nbv
