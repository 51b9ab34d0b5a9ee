#pragma once
// Command-line options shared by `register` and `replay`: the ICP pyramid and the normals of
// recorded clouds, and loading a recorded file as surfels.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/point_normals.hpp"

namespace nbv::station {

struct RegistrationArguments {
    std::string voxels_m = "0.4,0.2,0.1,0.05";
    double normal_radius_m = 0.15;
    double max_rms_noise = 12.0;
    double min_overlap = 0.25;
    bool geometry_only = false;
    std::string metric = "point-to-plane";
    std::string weighting = "point-count";
    double search_factor = 2.5;
    double kernel_voxels = 0.5;
    int max_iterations = 40;
    double inlier_distance_m = 0.0;
};

void add_registration_options(CLI::App& cmd, RegistrationArguments& args);
/// The ICP parameters the options describe; throws InputError for bad values.
IcpParams icp_params_from(const RegistrationArguments& args);
NormalEstimationParams normal_params_from(const RegistrationArguments& args);

/// The format named by a file's extension: .3d, .pcd or .ply; InputError otherwise.
drivers::RecordedFormat format_of_file(const std::filesystem::path& path);

/// A recorded scan's surfels in its sensor frame: the file's normals where it has them, else
/// estimated (oriented toward the sensor at the origin). FileErrors become InputErrors.
SurfelCloud load_surfels(const std::filesystem::path& path, drivers::RecordedFormat format,
                         const NormalEstimationParams& normals, drivers::RecordedScan* scan_out = nullptr);

}  // namespace nbv::station
