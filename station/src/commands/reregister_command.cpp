// `station reregister SESSION...`: the map's front end measured on what missions really saw.
// Each image of a simulated session is registered again, as the mission registers a new image
// (ScanMap::add_scan with the mission's parameters and the image's own correction bound), but
// against the images before it at their true poses and from a guess drawn from the odometry
// uncertainty the mission gave it. A registration accepted far from the truth is one a mission
// would have built on; the counts over many sessions (a suite's runs) judge a change of the
// registration without the planning's feedback (the same views every time). With --from-mission
// each image starts from the mission's own guess instead, against the model images the mission
// used at the poses the mission ended with: the mission's registration again, to find what it
// did wrong and try a change on exactly that.
#include "commands/reregister_command.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>

#include "checkpoint_json.hpp"
#include "cli_support.hpp"
#include "commands/explore_resume.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/sim/pose_errors.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv::station {
namespace {

namespace fs = std::filesystem;

struct Args {
    std::vector<std::string> sessions;
    unsigned seed = 1;
    double wrong_m = 0.10;
    double wrong_deg = 1.0;
    std::string csv;
    bool from_mission = false;
};

struct Attempt {
    std::string session, image;
    double guess_m = 0.0, guess_deg = 0.0;  ///< the guess's error
    bool registered = false;
    double error_m = 0.0, error_deg = 0.0;  ///< the result's error (the guess's where refused)
    Rejection rejection = Rejection::None;
    int left_to_guess = 0;  ///< directions the registration left to the guess (degenerate)
    double from_mission_m = 0.0, from_mission_deg = 0.0;  ///< the result against the mission's pose
};

/// `T` moved by a planar error drawn from `covariance` (x, y, yaw of the scanner, map frame).
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, const Eigen::Matrix3d& covariance, std::mt19937& rng) {
    std::normal_distribution<double> normal;
    const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
    const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
    const Eigen::Vector3d e = llt.info() == Eigen::Success ? Eigen::Vector3d(llt.matrixL() * z) : Eigen::Vector3d::Zero();
    Eigen::Isometry3d out = T;
    out.linear() = Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix() * T.linear();
    out.translation() += Eigen::Vector3d(e.x(), e.y(), 0.0);
    return out;
}

void planar_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double& m, double& deg) {
    m = (a.translation() - b.translation()).head<2>().norm();
    deg = rad_to_deg(Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle());
}

/// A session's images at their true poses (truth.json's robot poses with the session's robot),
/// each with the correction bound the mission gave it (resume.json), and their points.
struct TrueImages {
    std::vector<MappedScanRecord> records;  ///< registered, at the truth
    std::vector<SurfelCloud> clouds;
    std::vector<MappedScanRecord> mission;  ///< as the mission ended: its poses, guesses, models
};

TrueImages true_images(const fs::path& session) {
    const RobotDescription robot = [&] {
        try {
            return drivers::read_robot_file(session / "robot.yaml");
        } catch (const drivers::FileError& e) {
            throw InputError(e.what());
        }
    }();
    std::vector<drivers::TruthPose> truth;
    try {
        truth = drivers::read_truth_json(session / "truth.json");
    } catch (const drivers::FileError& e) {
        throw InputError(e.what() + std::string(" (reregister needs a simulated session)"));
    }
    const fs::path file = session / "resume.json";
    const std::optional<nlohmann::json> saved = read_checkpoint_file(file);
    if (!saved) throw InputError("'" + file.string() + "' is missing: reregister needs the session's checkpoint");
    const MissionCheckpoint checkpoint = checkpoint_from_json(saved->at("mission"), file);
    if (checkpoint.images.empty()) throw InputError(file.string() + ": no images");
    std::map<std::string, Pose2> true_pose;
    for (const drivers::TruthPose& t : truth) true_pose[t.name] = t.pose;
    const double floor_z = floor_z_from_scan(checkpoint.images.front().T_map_scan, robot);
    TrueImages out;
    out.mission = checkpoint.images;
    for (MappedScanRecord& r : out.mission) r.registered = true;  // each was a model image when used
    for (const MappedScanRecord& image : checkpoint.images) {
        const auto t = true_pose.find(image.name);
        if (t == true_pose.end()) throw InputError(session.string() + ": no truth for " + image.name);
        MappedScanRecord r = image;
        r.T_map_scan = r.T_map_scan_guess = t->second.to_isometry(floor_z) * robot.T_robot_scanner;
        r.registered = true;
        r.failure.clear();
        r.model_images.clear();
        out.records.push_back(std::move(r));
        out.clouds.push_back(read_image_cloud(session / "images" / (image.name + ".ply")));
    }
    return out;
}

std::vector<Attempt> reregister(const fs::path& session, const Args& args) {
    const TrueImages images = true_images(session);
    const std::vector<MappedScanRecord>& records = images.records;
    const std::vector<SurfelCloud>& clouds = images.clouds;
    ScanMapParams params = MissionParams{}.map;
    params.graph.enabled = false;  // the front end alone: the registration against the model
    std::mt19937 rng(args.seed);
    std::vector<Attempt> out;
    for (std::size_t i = 1; i < records.size(); ++i) {
        if (!records[i].limit) continue;
        const CorrectionLimit& limit = *records[i].limit;
        const Eigen::Isometry3d T_true = records[i].T_map_scan;
        const MappedScanRecord& mission = images.mission[i];
        const Eigen::Isometry3d guess =
            args.from_mission ? mission.T_map_scan_guess : perturbed(T_true, limit.planar_covariance, rng);
        // The model: with --from-mission the images the mission used, else only the earlier
        // images the model can take (ScanMap::overlapping: within overlap_distance_m of the
        // guess, the nearest max_model_images): restoring all of them for every image costs
        // their range images again and again.
        std::vector<std::size_t> model;
        if (args.from_mission) {
            for (int k : mission.model_images) {
                if (k >= 0 && static_cast<std::size_t>(k) < i) model.push_back(static_cast<std::size_t>(k));
            }
        } else {
            std::vector<std::pair<double, std::size_t>> near;
            for (std::size_t k = 0; k < i; ++k) {
                const double d = (records[k].T_map_scan.translation() - guess.translation()).norm();
                if (d <= params.overlap_distance_m) near.push_back({d, k});
            }
            std::sort(near.begin(), near.end());
            near.resize(std::min<std::size_t>(near.size(), params.max_model_images));
            for (const auto& [d, k] : near) model.push_back(k);
        }
        const std::vector<MappedScanRecord>& poses = args.from_mission ? images.mission : records;
        std::vector<MappedScanRecord> model_records;
        std::vector<SurfelCloud> model_clouds;
        for (std::size_t k : model) {
            model_records.push_back(poses[k]);
            model_clouds.push_back(clouds[k]);
        }
        ScanMap map(params);
        map.restore(model_records, std::move(model_clouds), {}, {});
        const int index = map.add_scan(records[i].name, clouds[i], guess, limit);
        const MappedScan& s = map.scan(index);
        Attempt a;
        a.session = session.string();
        a.image = s.name;
        planar_error(guess, T_true, a.guess_m, a.guess_deg);
        a.registered = s.registered;
        planar_error(s.T_map_scan, T_true, a.error_m, a.error_deg);
        a.rejection = s.registration.rejection;
        a.left_to_guess = s.registration.degenerate_directions;
        planar_error(s.T_map_scan, mission.T_map_scan, a.from_mission_m, a.from_mission_deg);
        out.push_back(a);
    }
    return out;
}

/// Accepted beyond --wrong-m or --wrong-deg of the truth.
bool accepted_wrong(const Attempt& a, const Args& args) {
    return a.registered && (a.error_m > args.wrong_m || a.error_deg > args.wrong_deg);
}

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

int run_reregister(const Args& args) {
    std::vector<Attempt> all;
    for (const std::string& s : args.sessions) {
        const std::vector<Attempt> a = reregister(s, args);
        int wrong = 0;
        for (const Attempt& x : a) wrong += accepted_wrong(x, args);
        spdlog::info("{}: {} images, {} accepted wrong", s, a.size(), wrong);
        all.insert(all.end(), a.begin(), a.end());
    }
    if (!args.csv.empty()) {
        std::ofstream csv(args.csv);
        if (!csv) throw InputError("--csv: cannot write '" + args.csv + "'");
        csv << "session,image,guess_m,guess_deg,registered,error_m,error_deg,rejection,left_to_guess,from_mission_m,"
               "from_mission_deg\n";
        for (const Attempt& a : all) {
            csv << a.session << ',' << a.image << ',' << a.guess_m << ',' << a.guess_deg << ',' << a.registered << ','
                << a.error_m << ',' << a.error_deg << ',' << to_string(a.rejection) << ',' << a.left_to_guess << ','
                << a.from_mission_m << ',' << a.from_mission_deg << '\n';
        }
    }
    int accepted = 0, wrong = 0, partial = 0, partial_wrong = 0;
    std::vector<double> errors;
    std::map<std::string, int> refused;
    for (const Attempt& a : all) {
        if (!a.registered) {
            ++refused[to_string(a.rejection)];
            continue;
        }
        ++accepted;
        errors.push_back(a.error_m);
        const bool off = accepted_wrong(a, args);
        wrong += off;
        partial += a.left_to_guess > 0;
        partial_wrong += off && a.left_to_guess > 0;
    }
    std::printf("%zu registrations: %d accepted (%d of them beyond %.0f cm or %.1f deg), %zu refused\n", all.size(),
                accepted, wrong, 100.0 * args.wrong_m, args.wrong_deg, all.size() - accepted);
    std::printf("accepted with directions left to the guess: %d (%d of them beyond)\n", partial, partial_wrong);
    std::printf("accepted: error median %.2f cm, 95%% %.2f cm, max %.1f cm\n", 100.0 * quantile(errors, 0.5),
                100.0 * quantile(errors, 0.95), 100.0 * quantile(errors, 1.0));
    for (const auto& [why, n] : refused) std::printf("refused %s: %d\n", why.c_str(), n);
    return kExitOk;
}

}  // namespace

void register_reregister_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "reregister",
        "Register each image of simulated sessions again as a mission does (the mission's registration parameters, "
        "the image's correction bound), against the images before it at their true poses, from a guess drawn from "
        "the odometry uncertainty the mission gave it; print how many were accepted, how many of those wrong, and "
        "why the others were refused");
    cmd->add_option("SESSION", args->sessions, "Explored simulated sessions (with truth.json and resume.json)")
        ->required()
        ->check(CLI::ExistingDirectory);
    cmd->add_option("--seed", args->seed, "Seed of the guesses' errors (default 1)");
    cmd->add_option("--wrong-m", args->wrong_m, "An accepted registration this far from the truth is wrong (default 0.10)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--wrong-deg", args->wrong_deg, "... or turned this far (default 1.0)")->check(CLI::PositiveNumber);
    cmd->add_option("--csv", args->csv,
                    "Write each registration as a CSV row (with from_mission_m/deg: the result against the pose the "
                    "mission ended with for that image)");
    cmd->add_flag("--from-mission", args->from_mission,
                  "Start each image from the mission's own guess (its odometry), against the model images the mission "
                  "used at the poses the mission ended with, instead of from a drawn guess against the truth: the "
                  "mission's registrations again (their model's poses at the time are not kept; the graph may have "
                  "moved them since)");
    cmd->callback([&run, args] { run = [args] { return run_reregister(*args); }; });
}

}  // namespace nbv::station
