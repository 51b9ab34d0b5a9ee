#include "commands/register_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "registration_options.hpp"

namespace nbv::station {
namespace {

struct RegisterArguments {
    std::string target, source;
    std::string init = "0,0,0,0,0,0";
    RegistrationArguments registration;
};

/// X,Y,Z in metres, ROLL,PITCH,YAW in degrees: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d parse_pose6(const std::string& text, const std::string& what) {
    const std::vector<double> v = parse_number_list(text, 6, what);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    T.linear() = (Eigen::AngleAxisd(deg_to_rad(v[5]), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(deg_to_rad(v[4]), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(deg_to_rad(v[3]), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return T;
}

int run_register(const RegisterArguments& args) {
    const Eigen::Isometry3d init = parse_pose6(args.init, "--init");
    const IcpParams icp = icp_params_from(args.registration);
    const NormalEstimationParams normals = normal_params_from(args.registration);
    const SurfelCloud target = load_surfels(args.target, format_of_file(args.target), normals);
    const SurfelCloud source = load_surfels(args.source, format_of_file(args.source), normals);

    const auto start = std::chrono::steady_clock::now();
    const IcpResult r = register_icp(target, source, init, icp);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    nlohmann::json matrix = nlohmann::json::array();
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) matrix.push_back(r.T_target_source.matrix()(row, col));
    }
    const nlohmann::json out = {{"target", args.target},
                                {"source", args.source},
                                {"T_target_source", matrix},
                                {"accepted", r.accepted()},
                                {"rejection", to_string(r.rejection)},
                                {"failure", r.failure},
                                {"iterations", r.iterations},
                                {"inliers", r.inliers},
                                {"overlap", r.overlap},
                                {"rms_m", r.rms_m},
                                {"noise_m", r.noise_m},
                                {"remission_rms", r.remission_rms},
                                {"time_s", seconds}};
    std::printf("%s\n", out.dump(2).c_str());
    if (!r.accepted()) spdlog::warn("registration failed: {}", r.failure);
    return r.accepted() ? kExitOk : kExitFailure;
}

}  // namespace

void register_register_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<RegisterArguments>();
    CLI::App* cmd = app.add_subcommand(
        "register",
        "Register SOURCE to TARGET (recorded scans: .3d, .pcd or .ply) and print JSON: "
        "T_target_source (row-major 4x4, metres), accepted, rejection, iterations, rms_m, noise_m, "
        "time_s. Exit 0 when the result is accepted, 1 when it is not (the reason in 'rejection', "
        "with its figures in 'failure')");
    cmd->add_option("TARGET", args->target, "The fixed scan")->required()->check(CLI::ExistingFile);
    cmd->add_option("SOURCE", args->source, "The scan that is moved")->required()->check(CLI::ExistingFile);
    cmd->add_option("--init", args->init,
                    "Initial T_target_source X,Y,Z,ROLL,PITCH,YAW: metres and degrees, "
                    "R = Rz(yaw) Ry(pitch) Rx(roll) (default 0,0,0,0,0,0)");
    add_registration_options(*cmd, args->registration);
    cmd->callback([&run, args] { run = [args] { return run_register(*args); }; });
}

}  // namespace nbv::station
