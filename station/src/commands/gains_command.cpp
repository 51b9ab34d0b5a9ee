// `station gains SESSION...`: how well the view rating foretells what a stop adds, measured on
// what missions really did. For each stop of an explored, evaluated simulated session (the
// images taken at one robot position), the grid is built from the images before it at the poses
// the mission ended with (as `station review` builds it: each image's points and the disc the
// robot stood on; not the drives between, nor the bumps), the views are rated as ExploreRoom
// rates them (every door found masked), and the stop's position gets the gain the planner would
// have read there: its best window's unknown part, plus the opposite window's for a stop of two
// images; for a ring of three or more, the unknown hits of the whole turn. Against it stands
// what the stop added: the share of the visible surface its images first covered
// (evaluation.json's completeness_by_image). A rating that foretells well ranks the stops as
// they added (Spearman's rho near 1); stops that add little are the planner's waste. The same
// views every time: a change of the rating is judged without the missions' feedback.
#include "commands/gains_command.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "cli_support.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "nbv/drivers/sim/pose_errors.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "nbv/engine/planning/doors.hpp"

namespace nbv::station {
namespace {

namespace fs = std::filesystem;

struct Args {
    std::vector<std::string> sessions;
    std::string csv;
    double little_pct = 0.5;
};

struct RatedStop {
    std::string session, first_image;
    int images = 0;
    bool candidate = false;   ///< the stop's cell is a candidate on the grid before it
    double predicted = 0.0;   ///< the gain the rating gives it (beams, weighted by g(d))
    double added_pct = 0.0;   ///< the visible surface its images first covered, in %
};

std::vector<double> completeness_by_image(const fs::path& session) {
    for (const fs::path& file : {session / "evaluation.json", session.parent_path() / "evaluation.json"}) {
        std::ifstream in(file);
        if (!in) continue;
        try {
            return nlohmann::json::parse(in).at("completeness_by_image").get<std::vector<double>>();
        } catch (const nlohmann::json::exception& e) {
            throw InputError(file.string() + ": no completeness_by_image (" + e.what() + ")");
        }
    }
    throw InputError(session.string() + ": no evaluation.json in it or beside it (run `station evaluate` first)");
}

/// The gain the planner reads at `xy` on `grid` for a stop of `images` images.
std::optional<double> gain_at(const AttributedGrid& grid, const Eigen::Vector2d& xy, int images) {
    const NbvParams params;
    const std::vector<std::uint8_t> openings = door_openings(grid, find_doors(grid, params.doors));
    const ViewRatings ratings = rate_views(grid, params.room_rating, openings);
    const auto cell = grid.cell_of(xy);
    if (!cell || ratings.at(cell->x(), cell->y()) < 0) return std::nullopt;
    const std::size_t i = ratings.index(cell->x(), cell->y());
    if (images >= 3) return static_cast<double>(ratings.unknown_hits[i]);
    return ratings.gain[i] + (images == 2 ? ratings.opposite_gain[i] : 0.0f);
}

/// What a session must hold besides its images, read and checked before any rating (cheap).
struct SessionInputs {
    fs::path session;
    RobotDescription robot;
    std::vector<drivers::TruthPose> truth;
    std::vector<double> completeness;
};

SessionInputs read_inputs(const fs::path& session) {
    SessionInputs in{session, {}, {}, {}};
    std::size_t images = 0;
    try {
        in.robot = drivers::read_robot_file(session / "robot.yaml");
        in.truth = drivers::read_truth_json(session / "truth.json");
        images = drivers::read_poses_json(session / "poses.json").size();
    } catch (const drivers::FileError& e) {
        throw InputError(e.what() + std::string(" (gains needs an explored simulated session)"));
    }
    in.completeness = completeness_by_image(session);
    if (images == 0 || in.truth.size() != images || in.completeness.size() != images) {
        throw InputError(session.string() + ": " + std::to_string(images) + " images, " +
                         std::to_string(in.truth.size()) + " true poses and " +
                         std::to_string(in.completeness.size()) + " completeness figures: they must be as many");
    }
    return in;
}

std::vector<RatedStop> rate_stops(const SessionInputs& in) {
    const fs::path& session = in.session;
    const RobotDescription& robot = in.robot;
    const std::vector<double>& completeness = in.completeness;
    std::vector<drivers::SessionImage> images;
    try {
        images = drivers::read_session_images(session);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    if (images.size() != completeness.size()) throw InputError(session.string() + ": poses.json changed while rated");
    GridConfig config;
    config.floor_z_m = floor_z_from_scan(images.front().pose.T_map_scan, robot);
    AttributedGrid grid(grid_config_for(robot, config));
    std::vector<RatedStop> out;
    const auto robot_xy = [&](std::size_t i) -> Eigen::Vector2d {
        return robot_pose_from_scan(images[i].pose.T_map_scan, robot).translation();
    };
    std::size_t in_grid = 0;
    for (const auto& [first, last] : drivers::stops_of(in.truth)) {
        if (first == 0) continue;  // the first stop has no grid before it
        for (; in_grid < first; ++in_grid) {
            // As in the mission: an image that failed to register is only a guess, not in the grid.
            if (!images[in_grid].pose.registered && in_grid > 0) continue;
            grid.add_image(images[in_grid].scan.points, images[in_grid].pose.T_map_scan);
            grid.mark_driven(robot_xy(in_grid), robot.footprint_radius_m);
        }
        grid.update_indirect();
        RatedStop s;
        s.session = session.string();
        s.first_image = images[first].pose.name;
        s.images = static_cast<int>(last - first + 1);
        const std::optional<double> gain = gain_at(grid, robot_xy(first), s.images);
        s.candidate = gain.has_value();
        s.predicted = gain.value_or(0.0);
        s.added_pct = 100.0 * (completeness[last] - completeness[first - 1]);
        out.push_back(s);
    }
    return out;
}

/// Ranks, ties sharing their mean rank.
std::vector<double> ranks(const std::vector<double>& v) {
    std::vector<std::size_t> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (std::size_t k = 0; k < order.size();) {
        std::size_t e = k;
        while (e + 1 < order.size() && v[order[e + 1]] == v[order[k]]) ++e;
        for (std::size_t j = k; j <= e; ++j) r[order[j]] = 0.5 * static_cast<double>(k + e);
        k = e + 1;
    }
    return r;
}

/// Spearman's rank correlation of the stops' predicted and added (0 for fewer than 3).
double spearman(const std::vector<RatedStop>& stops) {
    if (stops.size() < 3) return 0.0;
    std::vector<double> p, a;
    for (const RatedStop& s : stops) p.push_back(s.predicted), a.push_back(s.added_pct);
    const std::vector<double> rp = ranks(p), ra = ranks(a);
    const double mp = std::accumulate(rp.begin(), rp.end(), 0.0) / rp.size();
    const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / ra.size();
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < rp.size(); ++i) {
        sxy += (rp[i] - mp) * (ra[i] - ma), sxx += (rp[i] - mp) * (rp[i] - mp), syy += (ra[i] - ma) * (ra[i] - ma);
    }
    return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

void print_class(const char* name, const std::vector<RatedStop>& stops, double little_pct) {
    if (stops.empty()) {
        std::printf("%s: none\n", name);
        return;
    }
    std::vector<double> added;
    for (const RatedStop& s : stops) added.push_back(s.added_pct);
    std::sort(added.begin(), added.end());
    const auto little = std::count_if(added.begin(), added.end(), [&](double a) { return a < little_pct; });
    std::printf("%s: %zu stops, rank correlation of the rated gain with the coverage added %.2f; added median %.2f%%, "
                "%.0f%% of them under %.1f%%\n",
                name, stops.size(), spearman(stops), added[added.size() / 2],
                100.0 * static_cast<double>(little) / static_cast<double>(stops.size()), little_pct);
}

int run_gains(const Args& args) {
    // Every session's inputs checked first: a bad one fails the command before the long part.
    std::vector<SessionInputs> inputs;
    for (const std::string& s : args.sessions) inputs.push_back(read_inputs(s));
    std::vector<RatedStop> all;
    for (const SessionInputs& in : inputs) {
        const std::vector<RatedStop> rated = rate_stops(in);
        spdlog::info("{}: {} stops rated", in.session.string(), rated.size());
        all.insert(all.end(), rated.begin(), rated.end());
    }
    if (!args.csv.empty()) {
        std::ofstream csv(args.csv);
        if (!csv) throw InputError("--csv: cannot write '" + args.csv + "'");
        csv << "session,first_image,images,candidate,predicted_gain,added_pct\n";
        for (const RatedStop& s : all) {
            csv << s.session << ',' << s.first_image << ',' << s.images << ',' << s.candidate << ',' << s.predicted
                << ',' << s.added_pct << '\n';
        }
    }
    std::vector<RatedStop> views, rings;
    int not_candidates = 0;
    for (const RatedStop& s : all) {
        if (!s.candidate) {
            ++not_candidates;
            continue;
        }
        (s.images >= 3 ? rings : views).push_back(s);
    }
    print_class("views (1-2 images)", views, args.little_pct);
    print_class("rings (3 or more)", rings, args.little_pct);
    std::printf("stops whose position is no candidate on the grid before them: %d of %zu\n", not_candidates, all.size());
    return kExitOk;
}

}  // namespace

void register_gains_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "gains",
        "Rate each stop of explored, evaluated simulated sessions as the planner would have rated it (on the grid of "
        "the images before it, at the poses the mission ended with) and set that against the share of the visible "
        "surface the stop added (evaluation.json's completeness_by_image): the rank correlation of the two, and how "
        "many stops added little");
    cmd->add_option("SESSION", args->sessions,
                    "Explored simulated sessions (with truth.json and robot.yaml), each evaluated: evaluation.json in "
                    "it or beside it (as `station suite` lays out its runs)")
        ->required()
        ->check(CLI::ExistingDirectory);
    cmd->add_option("--csv", args->csv, "Write each stop as a CSV row");
    cmd->add_option("--little", args->little_pct, "A stop that adds less than this share of the visible surface, in %, "
                                                  "adds little (default 0.5)")
        ->check(CLI::PositiveNumber);
    cmd->callback([&run, args] { run = [args] { return run_gains(*args); }; });
}

}  // namespace nbv::station
