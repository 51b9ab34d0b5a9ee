#include "commands/session_commands.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "nbv/drivers/sim/model_evaluation.hpp"
#include "nbv/drivers/sim/pose_errors.hpp"
#include "nbv/engine/robot_description.hpp"
#include "session_dir.hpp"
#include "robot_options.hpp"
#include "world_options.hpp"

namespace nbv::station {
namespace {

std::vector<drivers::SessionImage> load_session(const std::filesystem::path& dir) {
    try {
        return drivers::read_session_images(dir);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

/// The start pose a session's summary.json records.
Pose2 session_start(const std::filesystem::path& dir) {
    const std::filesystem::path file = dir / "summary.json";
    std::optional<std::string> text;
    try {
        text = drivers::read_optional_file(file);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    if (!text) throw InputError(file.string() + ": missing; evaluate needs an exploration session");
    try {
        const nlohmann::json j = nlohmann::json::parse(*text);
        const auto& s = j.at("start");
        return {s.at("x").get<double>(), s.at("y").get<double>(), deg_to_rad(s.at("yaw_deg").get<double>())};
    } catch (const std::exception& e) {
        throw InputError(file.string() + ": no usable start pose (" + e.what() + ")");
    }
}

/// Each image's pose against the simulator's truth (truth.json), where the session has it.
nlohmann::json pose_error_json(const std::filesystem::path& dir, const std::vector<drivers::SessionImage>& images,
                               const RobotDescription& robot) {
    const std::filesystem::path file = dir / "truth.json";
    if (!std::filesystem::exists(file)) return nullptr;
    std::vector<drivers::TruthPose> truth;
    try {
        truth = drivers::read_truth_json(file);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    std::vector<drivers::SessionPose> poses;
    for (const auto& image : images) poses.push_back(image.pose);
    const drivers::PoseErrors e = drivers::pose_errors(poses, truth, robot.T_robot_scanner);
    nlohmann::json each = nlohmann::json::array();
    for (const auto& i : e.images) {
        each.push_back({{"name", i.name},
                        {"position_m", i.position_m},
                        {"heading_deg", rad_to_deg(i.heading_rad)},
                        {"registered", i.registered}});
    }
    return {{"max_m", e.max_position_m}, {"median_m", e.median_position_m}, {"model_max_m", e.model_max_position_m},
            {"max_heading_deg", rad_to_deg(e.max_heading_rad)}, {"worst", e.worst}, {"images", each}};
}

/// The completeness after each image, in the order they were taken.
nlohmann::json completeness_by_image(const drivers::ModelEvaluation& e) {
    nlohmann::json out = nlohmann::json::array();
    for (const std::size_t covered : e.covered_by_image) {
        out.push_back(e.visible_samples ? static_cast<double>(covered) / e.visible_samples : 0.0);
    }
    return out;
}

struct EvaluateArguments {
    std::string session;
    WorldArguments world;
    int rays = 6000;
    std::string robot;  ///< --robot; default: the session's robot.yaml
};

int run_evaluate(const EvaluateArguments& args) {
    const auto begin = std::chrono::steady_clock::now();
    const std::filesystem::path folder = require_session(args.session, "session");
    const auto images = load_session(folder);
    const Pose2 start = session_start(folder);
    WorldArguments world_args = args.world;
    world_args.start_xy = start.translation();
    const drivers::WorldMesh world = load_world_from(world_args);
    const ScanMesh model = drivers::session_model_points(images);
    const RobotDescription robot = session_robot(args.robot, folder);
    drivers::EvaluationParams params;
    params.rays_per_probe = args.rays;
    params.footprint_radius_m = robot.footprint_radius_m;
    params.robot_height_m = robot.height_m;
    params.sensor_height_m = robot.T_robot_scanner.translation().z();
    drivers::ModelEvaluation e;
    try {
        std::vector<std::size_t> image_points;
        for (const auto& image : images) image_points.push_back(drivers::in_model(image) ? image.scan.points.size() : 0);
        e = drivers::evaluate_model(world, model.vertices, start, params, image_points);
    } catch (const std::invalid_argument& error) {
        throw InputError(std::string("session start: ") + error.what() + " (is --world the session's world?)");
    }
    const nlohmann::json j = {
        {"session", args.session},
        {"images", images.size()},
        {"unregistered_images", std::count_if(images.begin(), images.end(), [](const auto& i) { return !drivers::in_model(i); })},
        {"completeness", e.completeness},
        {"visible_samples", e.visible_samples},
        {"covered_samples", e.covered_samples},
        {"completeness_by_image", completeness_by_image(e)},
        {"completeness_distance_m", params.completeness_distance_m},
        {"probes", e.probes},
        {"model_points", e.model_points},
        {"accuracy", {{"mean_m", e.mean_error_m}, {"median_m", e.median_error_m}, {"p95_m", e.p95_error_m},
                      {"share_beyond_m", params.outlier_distance_m}, {"share_beyond", e.share_beyond_outlier}}},
        {"pose_error", pose_error_json(folder, images, robot)},
        {"time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count()}};
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
}

}  // namespace

void register_evaluate_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<EvaluateArguments>();
    CLI::App* cmd = app.add_subcommand(
        "evaluate", "Compare an exploration session's model (its registered images) with the world's mesh (the "
                    "truth): completeness (share of the surfaces visible from the free space with a model point "
                    "within 5 cm), accuracy (model points' distances to the surface) and each image's pose error "
                    "against truth.json, as JSON");
    cmd->add_option("session", args->session, "The session folder")->required();
    add_world_options(*cmd, args->world);
    cmd->add_option("--robot", args->robot,
                    "Robot file (docs/ROBOT.md); default: the session's robot.yaml, else the built-in robot");
    cmd->add_option("--rays", args->rays, "Rays per probe position for the visible surface (default 6000)")
        ->check(CLI::Range(100, 200000));
    cmd->callback([&run, args] { run = [args] { return run_evaluate(*args); }; });
}

}  // namespace nbv::station
