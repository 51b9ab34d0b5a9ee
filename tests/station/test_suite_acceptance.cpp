// Issue 22's acceptance on three small worlds of the random-building suite, as `station suite`
// runs them (docs/SUITE.md): the three smallest of worlds 1-30 by floor area, mission seed 1,
// the default robot, no image limit. The full suite is a benchmark (docs/PERFORMANCE.md); this
// is the part of it CI can afford. The greedy-cover bound needs the oracle, which CI does not
// build, so stops are not asserted here.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;

/// One row of suite.csv, by column name.
using CsvRow = std::map<std::string, std::string>;

std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (const char c : line) {
        if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            cells.push_back(cell);
            cell.clear();
        } else {
            cell += c;
        }
    }
    cells.push_back(cell);
    return cells;
}

std::vector<CsvRow> read_suite_csv(const fs::path& file) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split_csv(line);
    std::vector<CsvRow> rows;
    while (std::getline(in, line)) {
        const std::vector<std::string> cells = split_csv(line);
        CsvRow row;
        for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
        rows.push_back(row);
    }
    return rows;
}

double number(const CsvRow& row, const std::string& column) {
    const auto it = row.find(column);
    if (it == row.end() || it->second.empty() || it->second == "-") return NAN;
    return std::stod(it->second);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

TEST(SuiteAcceptance, ThreeSmallWorldsMeetIssue22sAcceptance) {
    const fs::path dir = testing::temp_dir("suite_acceptance");
    const std::vector<int> worlds = {19, 23, 24};
    // The three runs at once, each its own suite folder: 2 cores share them.
    std::vector<std::future<testing::CliRun>> runs;
    for (const int w : worlds) {
        const std::string args = "suite --worlds 1 --first-world " + std::to_string(w) + " --seeds 1 --jobs 1 --out " +
                                 (dir / ("w" + std::to_string(w))).string();
        runs.push_back(std::async(std::launch::async, [args] { return testing::station(args); }));
    }
    std::vector<double> completeness, max_pose;
    for (std::size_t i = 0; i < worlds.size(); ++i) {
        const testing::CliRun run = runs[i].get();
        const std::string world = "world " + std::to_string(worlds[i]);
        ASSERT_EQ(run.exit_code, 0) << world << "\n" << run.output;
        const auto rows = read_suite_csv(dir / ("w" + std::to_string(worlds[i])) / "suite.csv");
        ASSERT_EQ(rows.size(), 1u) << world;
        const CsvRow& row = rows.front();
        EXPECT_EQ(row.at("finished"), "1") << world << ": " << row.at("end_reason") << row.at("error");
        EXPECT_EQ(row.at("explore_exit"), "0") << world;
        EXPECT_GE(number(row, "completeness"), 0.90) << world;
        EXPECT_LE(number(row, "outliers"), 0.01) << world;
        completeness.push_back(number(row, "completeness"));
        max_pose.push_back(number(row, "max_pose_m"));
    }
    EXPECT_GE(median(completeness), 0.97);
    EXPECT_LE(median(max_pose), 0.05);
}

}  // namespace
}  // namespace nbv
