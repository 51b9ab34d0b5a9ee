#pragma once
// The exploration suite's table: one row per (world, seed) run, read from the run's files
// (world.json, summary.json, truth.json, evaluation.json, the oracle's cover.json), and the
// distribution over the runs with the acceptance of issue 22.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace nbv::station {

struct SuiteRow {
    int world = 0;
    std::uint64_t seed = 0;
    std::string shape, cases;  ///< the corridor's shape; the hard cases the world holds
    double area_m2 = 0.0;
    int explore_exit = -1;
    bool finished = false;
    std::string end_reason;
    int images = 0, stops = 0;
    std::optional<int> greedy_stops;  ///< the oracle's greedy cover: positions for 95%
    /// The stops taken until the model first held 95% of the visible surface (evaluation.json's
    /// completeness_by_image): the like of the greedy bound; empty where it never did.
    std::optional<int> stops_to_95;
    double path_m = 0.0, mission_min = 0.0, wall_s = 0.0;
    std::optional<double> completeness, outliers, max_pose_m, median_pose_m;
    std::optional<double> model_max_pose_m;  ///< among the registered images (the model's)
    std::optional<int> unregistered;         ///< images left at their odometry guess, out of the model
    int doors_true = 0, doors_found = 0, doors_used = 0, doors_false = 0;
    std::string rooms;  ///< "3 rooms, 1 floor"
    std::string error;  ///< why a run has no figures
};

struct SuiteRunFiles {
    std::filesystem::path world_json, session, evaluation_json, cover_json;
};

/// Reads one run; a missing or broken file leaves its figures empty and says so in `error`.
SuiteRow read_suite_row(int world, std::uint64_t seed, int explore_exit, const SuiteRunFiles& files);

/// The table as CSV, and as Markdown with the distribution and the acceptance below it.
std::string suite_csv(const std::vector<SuiteRow>& rows);
std::string suite_markdown(const std::vector<SuiteRow>& rows);

}  // namespace nbv::station
