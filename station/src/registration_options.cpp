#include "registration_options.hpp"

#include <spdlog/spdlog.h>

#include "cli_support.hpp"

namespace nbv::station {

void add_registration_options(CLI::App& cmd, RegistrationArguments& args) {
    cmd.add_option("--voxels", args.voxels_m,
                   "Voxel sizes of the ICP pyramid in metres, coarse to fine (default "
                   "0.4,0.2,0.1,0.05)");
    cmd.add_option("--normal-radius", args.normal_radius_m,
                   "Neighbourhood radius in metres for normals of clouds without a depth-image "
                   "grid (default 0.15)");
    cmd.add_option("--max-rms-noise", args.max_rms_noise,
                   "Largest point-to-plane RMS for an accepted result, in units of the two "
                   "clouds' noise about their local planes, measured in each cloud (default 12)");
    cmd.add_option("--min-overlap", args.min_overlap,
                   "Smallest share of source surfels paired at the finest level (default 0.25)");
    cmd.add_option("--metric", args.metric,
                   "Error metric: point-to-plane (default; with the remission term) or "
                   "point-to-point (nearest points, as PCL's ICP)")
        ->check(CLI::IsMember({"point-to-plane", "point-to-point"}));
    cmd.add_option("--weighting", args.weighting,
                   "Weight of a pair at the finest level: point-count (default; the raw points "
                   "its source surfel averages: the dense near field decides, as a real scanner "
                   "whose images bend a little with range needs) or inverse-variance (of the "
                   "difference of the two surfels' means: least error for pure range noise)")
        ->check(CLI::IsMember({"point-count", "inverse-variance"}));
    cmd.add_option("--search-factor", args.search_factor,
                   "Pairs are searched within this many voxels of each level (default 2.5)");
    cmd.add_option("--kernel", args.kernel_voxels,
                   "Cauchy kernel width in voxels of each level; 0: no robust kernel (default 0.5)");
    cmd.add_option("--max-iterations", args.max_iterations,
                   "Gauss-Newton iterations at most per pyramid level (default 40)");
    cmd.add_option("--inlier-distance", args.inlier_distance_m,
                   "Pairs closer than this (m) count for overlap and RMS; 0: two finest voxels "
                   "(default 0)");
    cmd.add_flag("--geometry-only", args.geometry_only,
                 "Leave remission out of pairing and error (geometry alone)");
}

IcpParams icp_params_from(const RegistrationArguments& args) {
    IcpParams p;
    p.voxel_sizes_m.clear();
    const std::vector<double> voxels = parse_number_list(args.voxels_m, 0, "--voxels");
    for (double v : voxels) {
        if (!(v > 0)) throw InputError("--voxels: sizes must be positive, got " + std::to_string(v));
        p.voxel_sizes_m.push_back(v);
    }
    if (p.voxel_sizes_m.empty()) throw InputError("--voxels: give at least one size");
    if (!(args.max_rms_noise > 0)) throw InputError("--max-rms-noise must be positive");
    if (!(args.min_overlap >= 0 && args.min_overlap <= 1)) throw InputError("--min-overlap must be in [0, 1]");
    if (!(args.search_factor > 0)) throw InputError("--search-factor must be positive");
    p.search_radius_factor = args.search_factor;
    if (!(args.kernel_voxels >= 0)) throw InputError("--kernel must be 0 or positive");
    p.kernel_scale_voxels = args.kernel_voxels;
    if (args.max_iterations < 1) throw InputError("--max-iterations must be at least 1");
    p.max_iterations_per_level = args.max_iterations;
    if (!(args.inlier_distance_m >= 0)) throw InputError("--inlier-distance must be 0 or positive");
    p.inlier_distance_m = args.inlier_distance_m;
    p.metric = args.metric == "point-to-point" ? IcpMetric::PointToPoint : IcpMetric::PointToPlane;
    p.finest_weighting = args.weighting == "inverse-variance" ? SurfelWeighting::InverseVariance
                                                              : SurfelWeighting::PointCount;
    p.max_rms_noise_ratio = args.max_rms_noise;
    p.min_overlap = args.min_overlap;
    if (args.geometry_only) p.lambda_remission_m2 = 0, p.remission_residual_weight = 0;
    return p;
}

NormalEstimationParams normal_params_from(const RegistrationArguments& args) {
    if (!(args.normal_radius_m > 0)) throw InputError("--normal-radius must be positive");
    NormalEstimationParams p;
    p.radius_m = args.normal_radius_m;
    return p;
}

drivers::RecordedFormat format_of_file(const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    if (ext == ".3d") return drivers::RecordedFormat::ThreeDtk;
    if (ext == ".pcd" || ext == ".PCD") return drivers::RecordedFormat::Pcd;
    if (ext == ".ply" || ext == ".PLY") return drivers::RecordedFormat::Ply;
    throw InputError(path.string() + ": unknown extension '" + ext + "' (use .3d, .pcd or .ply)");
}

SurfelCloud load_surfels(const std::filesystem::path& path, drivers::RecordedFormat format,
                         const NormalEstimationParams& normals, drivers::RecordedScan* scan_out) {
    drivers::RecordedScan scan;
    try {
        scan = drivers::read_recorded_scan(path, format);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    std::vector<Eigen::Vector3f> colors;
    for (const Rgb8& c : scan.colors) colors.emplace_back(Eigen::Vector3f(c[0], c[1], c[2]) / 255.0f);
    const SurfelCloud cloud = surfels_from_points(scan.points, scan.normals, scan.remission, colors,
                                                  Eigen::Vector3f::Zero(), normals);
    spdlog::info("{}: {} points ({} invalid dropped), {} surfels with normals, noise {:.1f} mm",
                 path.string(), scan.points.size(), scan.dropped, cloud.size(), cloud.noise_m * 1000.0);
    if (cloud.empty()) throw InputError(path.string() + ": no point has a normal (try a larger --normal-radius)");
    if (scan_out) *scan_out = std::move(scan);
    return cloud;
}

}  // namespace nbv::station
