// `station gains` on a short exploration of the built-in building: each stop after the first
// rated on the grid of the images before it, against what it added to the evaluated model.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::station;

std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
    std::istringstream lines(testing::read_file(file));
    std::vector<std::vector<std::string>> rows;
    std::string line;
    std::getline(lines, line);  // the header
    while (std::getline(lines, line)) {
        std::vector<std::string> cells;
        std::istringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
        rows.push_back(cells);
    }
    return rows;
}

TEST(StationGains, RatesEachStopAgainstTheCoverageItAdded) {
    const fs::path dir = testing::temp_dir("gains_cli");
    const fs::path session = dir / "session";
    ASSERT_EQ(station("explore --max-scans 6 --out " + session.string()).exit_code, 3);
    const auto no_evaluation = station("gains " + session.string());
    EXPECT_EQ(no_evaluation.exit_code, 2);
    EXPECT_NE(no_evaluation.output.find("no evaluation.json"), std::string::npos) << no_evaluation.output;

    const auto evaluated = station("evaluate " + session.string() + " --rays 1000", false);
    ASSERT_EQ(evaluated.exit_code, 0) << evaluated.output;
    std::ofstream(session / "evaluation.json") << evaluated.output;
    const nlohmann::json e = nlohmann::json::parse(evaluated.output);
    const std::vector<double> c = e["completeness_by_image"].get<std::vector<double>>();
    ASSERT_EQ(c.size(), 6u);
    // The stops: consecutive images at one true position.
    std::ifstream truth_file(session / "truth.json");
    const nlohmann::json truth = nlohmann::json::parse(truth_file);
    std::vector<std::size_t> last_of_stop;
    for (std::size_t i = 0; i < truth["images"].size(); ++i) {
        const auto& t = truth["images"][i];
        const bool same = i > 0 && std::hypot(t["x"].get<double>() - truth["images"][i - 1]["x"].get<double>(),
                                              t["y"].get<double>() - truth["images"][i - 1]["y"].get<double>()) < 0.05;
        if (same) last_of_stop.back() = i; else last_of_stop.push_back(i);
    }
    ASSERT_GE(last_of_stop.size(), 3u);  // the first ring, then views

    const fs::path csv = dir / "gains.csv";
    const auto rated = station("gains " + session.string() + " --csv " + csv.string());
    ASSERT_EQ(rated.exit_code, 0) << rated.output;
    EXPECT_NE(rated.output.find("rank correlation of the rated gain with the coverage added"), std::string::npos)
        << rated.output;
    const auto rows = csv_rows(csv);
    ASSERT_EQ(rows.size(), last_of_stop.size() - 1) << testing::read_file(csv);  // every stop after the first
    double added = 0.0;
    for (const auto& row : rows) {
        ASSERT_EQ(row.size(), 6u);
        added += std::stod(row[5]);
    }
    // Together the stops added what the model gained after the first ring.
    EXPECT_NEAR(added, 100.0 * (c.back() - c[last_of_stop.front()]), 1e-3);
    // The first view after the ring was taken for what it would see: the rating there gains.
    EXPECT_EQ(rows.front()[3], "1");
    EXPECT_GT(std::stod(rows.front()[4]), 0.0) << testing::read_file(csv);

    // A folder that is no session among the sessions fails the command before any is rated.
    fs::create_directories(dir / "other");
    const auto among = station("gains " + session.string() + " " + (dir / "other").string());
    EXPECT_EQ(among.exit_code, 2);
    EXPECT_NE(among.output.find("robot.yaml"), std::string::npos) << among.output;
    EXPECT_EQ(among.output.find("stops rated"), std::string::npos) << among.output;

    // An evaluation of another session (a figure per image that is not this one's) is refused.
    nlohmann::json other = e;
    other["completeness_by_image"].erase(other["completeness_by_image"].size() - 1);
    std::ofstream(session / "evaluation.json") << other.dump();
    const auto mismatched = station("gains " + session.string());
    EXPECT_EQ(mismatched.exit_code, 2);
    EXPECT_NE(mismatched.output.find("must be as many"), std::string::npos) << mismatched.output;
}

}  // namespace
}  // namespace nbv
