#include "commands/suite_command.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_support.hpp"
#include "robot_options.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/world/world_obj_writer.hpp"
#include "nbv/engine/robot_description.hpp"
#include "random_building.hpp"
#include "suite/child_process.hpp"
#include "suite/suite_table.hpp"

namespace nbv::station {
namespace {

namespace fs = std::filesystem;

struct SuiteArguments {
    int worlds = 30;
    int seeds = 2;
    int first_world = 1;
    std::string out;
    int jobs = 1;
    std::string oracle;        ///< the oracle's executable: greedy-cover stop counts
    std::string explore_args;   ///< more options for every `explore`, split at spaces
    std::string evaluate_args;  ///< ... and for every `evaluate`
    bool rerun = false;
    std::string robot;  ///< --robot for every explore (evaluate reads it from the session)
};

std::string world_name(int w) {
    char b[16];
    std::snprintf(b, sizeof(b), "w%03d", w);
    return b;
}

struct Run {
    int world = 0;
    std::uint64_t seed = 0;
    fs::path world_dir, dir;
    std::string cover;  ///< the oracle's file in world_dir (it depends on the robot)
};

/// The world's files, written once (the same seed gives the same bytes, so a kept one is right).
void prepare_world(int w, const fs::path& dir) {
    if (fs::exists(dir / "world.json")) return;
    const assets::RandomLayout layout = assets::make_random_layout(static_cast<std::uint64_t>(w));
    drivers::write_world_obj(dir, "building", assets::make_random_building(layout));
    drivers::write_file_atomically(dir / "world.json", assets::layout_facts(layout).dump(2) + "\n");
}

nlohmann::json read_world(const fs::path& dir) {
    std::ifstream in(dir / "world.json");
    return nlohmann::json::parse(in);
}

std::string start_of(const nlohmann::json& world) {
    const auto& s = world.at("start");
    std::ostringstream os;
    os << s.at("x").get<double>() << ',' << s.at("y").get<double>() << ',' << s.at("yaw_deg").get<double>();
    return os.str();
}

void run_oracle(const SuiteArguments& args, const fs::path& world_dir, const std::string& cover) {
    if (fs::exists(world_dir / cover)) return;
    const nlohmann::json world = read_world(world_dir);
    const RobotDescription robot = load_robot(args.robot);
    const std::string start = std::to_string(world["start"]["x"].get<double>()) + "," +
                              std::to_string(world["start"]["y"].get<double>());
    const int code = run_child({args.oracle, (world_dir / "building.obj").string(), "--up", "y", "--start", start,
                                "--floor-z", "0", "--robot-radius", std::to_string(robot.footprint_radius_m),
                                "--robot-height", std::to_string(robot.height_m), "--cover-rays", "165000",
                                "--cover-out", (world_dir / cover).string(), "--stats",
                                (world_dir / "oracle_stats.json").string(), "--out", (world_dir / "truth.xyz").string()},
                               world_dir / "oracle.out", world_dir / "oracle.log");
    if (code != 0) spdlog::warn("oracle on {}: exit {} (see oracle.log)", world_dir.string(), code);
}

void append_words(std::vector<std::string>& argv, const std::string& words) {
    std::istringstream in(words);
    for (std::string w; in >> w;) argv.push_back(w);
}

/// explore, then evaluate; the exit codes go into run.json.
void execute(const SuiteArguments& args, const Run& run) {
    const std::string self = own_executable().string();
    const std::string obj = (run.world_dir / "building.obj").string();
    const fs::path session = run.dir / "session";
    fs::create_directories(run.dir);
    std::vector<std::string> explore = {self, "explore", "--world", obj, "--start", start_of(read_world(run.world_dir)),
                                        "--seed", std::to_string(run.seed), "--out", session.string(), "--force"};
    if (!args.robot.empty()) explore.insert(explore.end(), {"--robot", fs::absolute(args.robot).string()});
    append_words(explore, args.explore_args);
    const int explored = run_child(explore, run.dir / "explore.out", run.dir / "explore.log");
    int evaluated = -1;
    if (fs::exists(session / "summary.json")) {
        std::vector<std::string> evaluate = {self, "evaluate", session.string(), "--world", obj};
        append_words(evaluate, args.evaluate_args);
        evaluated = run_child(evaluate, run.dir / "evaluation.part", run.dir / "evaluate.log");
        if (evaluated == 0) fs::rename(run.dir / "evaluation.part", run.dir / "evaluation.json");
    }
    drivers::write_file_atomically(run.dir / "run.json",
                                   nlohmann::json{{"explore_exit", explored}, {"evaluate_exit", evaluated}}.dump() + "\n");
}

SuiteRow row_of(const Run& run) {
    int exit_code = -1;
    std::ifstream in(run.dir / "run.json");
    if (in) exit_code = nlohmann::json::parse(in, nullptr, false).value("explore_exit", -1);
    return read_suite_row(run.world, run.seed, exit_code,
                          {run.world_dir / "world.json", run.dir / "session", run.dir / "evaluation.json",
                           run.world_dir / run.cover});
}

void write_tables(const fs::path& out, const std::vector<Run>& runs) {
    std::vector<SuiteRow> rows;
    for (const Run& r : runs) {
        if (fs::exists(r.dir / "run.json")) rows.push_back(row_of(r));
    }
    drivers::write_file_atomically(out / "suite.csv", suite_csv(rows));
    drivers::write_file_atomically(out / "suite.md", suite_markdown(rows));
}

/// Runs `work(i)` for i in [0, n) on `jobs` threads.
void in_parallel(int n, int jobs, const std::function<void(int)>& work) {
    std::atomic<int> next{0};
    std::vector<std::thread> threads;
    for (int j = 0; j < std::max(1, jobs); ++j) {
        threads.emplace_back([&] {
            for (int i; (i = next++) < n;) work(i);
        });
    }
    for (auto& t : threads) t.join();
}

int run_suite(const SuiteArguments& args) {
    const fs::path out = args.out;
    std::error_code ec;
    fs::create_directories(out / "worlds", ec);
    if (ec) throw InputError("--out: cannot create '" + out.string() + "': " + ec.message());
    if (!args.oracle.empty() && !fs::is_regular_file(args.oracle)) {
        throw InputError("--oracle: '" + args.oracle + "' is not a file (build ../shared/tools/oracle first)");
    }
    const RobotDescription robot = load_robot(args.robot);  // a bad robot file fails here, before any run
    const std::string cover = args.robot.empty() ? "cover.json" : "cover-" + robot.name + ".json";
    std::vector<Run> runs;
    for (int w = args.first_world; w < args.first_world + args.worlds; ++w) {
        const fs::path world_dir = out / "worlds" / world_name(w);
        prepare_world(w, world_dir);
        for (int s = 1; s <= args.seeds; ++s) {
            runs.push_back({w, static_cast<std::uint64_t>(s), world_dir,
                            out / "runs" / (world_name(w) + "-s" + std::to_string(s)), cover});
        }
    }
    spdlog::info("suite: {} worlds x {} seeds in {} ({} jobs)", args.worlds, args.seeds, out.string(), args.jobs);
    if (!args.oracle.empty()) {
        in_parallel(args.worlds, args.jobs, [&](int i) {
            run_oracle(args, runs[static_cast<std::size_t>(i) * args.seeds].world_dir, cover);
            spdlog::info("oracle: {} done", world_name(args.first_world + i));
        });
    }
    std::mutex mutex;
    std::atomic<int> done{0};
    in_parallel(static_cast<int>(runs.size()), args.jobs, [&](int i) {
        const Run& run = runs[i];
        if (args.rerun || !fs::exists(run.dir / "run.json")) execute(args, run);
        const SuiteRow row = row_of(run);
        const std::lock_guard lock(mutex);
        spdlog::info("[{}/{}] {} seed {}: {} after {} images, completeness {}{}", ++done, runs.size(),
                     world_name(run.world), run.seed, row.finished ? "finished" : "stopped", row.images,
                     row.completeness ? std::to_string(*row.completeness) : "-",
                     row.error.empty() ? "" : " (" + row.error + ")");
        write_tables(out, runs);
    });
    write_tables(out, runs);
    std::printf("wrote %s and %s\n", (out / "suite.md").string().c_str(), (out / "suite.csv").string().c_str());
    return kExitOk;
}

}  // namespace

void register_suite_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<SuiteArguments>();
    CLI::App* cmd = app.add_subcommand(
        "suite", "Explore seeded random buildings (each world's seed is its number) with several mission seeds, "
                 "evaluate every run and write OUT/suite.md and OUT/suite.csv: one row per run and the "
                 "distribution with the acceptance (docs/SUITE.md). Kept runs are not run again");
    cmd->add_option("--worlds", args->worlds, "How many worlds (default 30)")->check(CLI::Range(1, 1000));
    cmd->add_option("--first-world", args->first_world, "The first world's number (default 1)")->check(CLI::Range(0, 1000000));
    cmd->add_option("--seeds", args->seeds, "Mission seeds 1..N per world (default 2)")->check(CLI::Range(1, 100));
    cmd->add_option("--out", args->out, "The suite's folder: worlds/, runs/, suite.md, suite.csv")->required();
    cmd->add_option("--jobs", args->jobs, "Runs at once (default 1; each uses every core when alone)")
        ->check(CLI::Range(1, 64));
    cmd->add_option("--oracle", args->oracle,
                    "The oracle's executable (../shared/tools/oracle, built out of tree): greedy-cover stops per "
                    "world for the stops / greedy column");
    cmd->add_option("--explore-args", args->explore_args, "More options for every explore, e.g. \"--max-scans 200\"");
    cmd->add_option("--evaluate-args", args->evaluate_args, "More options for every evaluate, e.g. \"--rays 2000\"");
    add_robot_option(*cmd, args->robot);
    cmd->add_flag("--rerun", args->rerun, "Run again the runs that are kept in OUT/runs");
    cmd->callback([&run, args] { run = [args] { return run_suite(*args); }; });
}

}  // namespace nbv::station
