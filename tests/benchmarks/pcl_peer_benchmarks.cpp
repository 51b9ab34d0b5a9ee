// Peers for the acquisition benchmarks, on the same simulated depth image as ours:
//   PCL's OrganizedFastMesh (triangulation of an organized cloud through its grid),
//   PCL's FastBilateralFilter (edge-preserving smoothing of an organized cloud), and
//   PCL's RangeImage::createFromPointCloud (a cloud about one origin into a range image, as
//   cloud_image does with a ROS robot's sweeps).
// Kept apart from acquisition_benchmarks.cpp so that PCL's heavy headers compile once.
#include <benchmark/benchmark.h>
#include <pcl/filters/fast_bilateral.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/range_image/range_image.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/surface/organized_fast_mesh.h>

#include <limits>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/cloud_image.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "peer_ratios.hpp"
#include "registration_pair.hpp"
#include "test_worlds.hpp"

namespace {

using namespace nbv;

// The same image as BM_FilterAndTriangulate: the built-in building at (3, 1, 0.3 rad), seed 1,
// invalid points removed.
const PointGrid& grid() {
    static const PointGrid g = [] {
        const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
        const RobotDescription robot;
        drivers::SimulatedRobot sim(world, {3.0, 1.0, 0.3}, robot);
        DepthImage image = sim.scanner().acquire().image;
        mark_invalid_points(image, robot);
        return PointGrid::from_image(image);
    }();
    return g;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr organized_cloud() {
    const PointGrid& g = grid();
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(g.cols, g.rows);
    cloud->is_dense = false;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int i = 0; i < g.size(); ++i) {
        auto& p = (*cloud)[i];
        if (g.valid[i]) {
            p.x = g.xyz[i].x(), p.y = g.xyz[i].y(), p.z = g.xyz[i].z();
        } else {
            p.x = p.y = p.z = nan;
        }
    }
    return cloud;
}

// The image's valid points as a sweep (unorganized, in line order).
std::vector<Eigen::Vector3f> sweep_points() {
    std::vector<Eigen::Vector3f> points;
    for (int i = 0; i < grid().size(); ++i) {
        if (grid().valid[i]) points.push_back(grid().xyz[i]);
    }
    return points;
}

void BM_Ours_CloudImage(benchmark::State& state) {
    const std::vector<Eigen::Vector3f> points = sweep_points();
    const RosiGeometry geometry;  // the image's own cells, 0.5 x 1 deg
    for (auto _ : state) benchmark::DoNotOptimize(cloud_image(points, {}, geometry).range_m.data());
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
}
BENCHMARK(BM_Ours_CloudImage)->Unit(benchmark::kMillisecond);

// The same points into PCL's spherical range image at 0.5 deg, the nearest point of a cell kept.
void BM_Pcl_RangeImage(benchmark::State& state) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    for (const Eigen::Vector3f& p : sweep_points()) cloud.push_back({p.x(), p.y(), p.z()});
    pcl::RangeImage image;
    for (auto _ : state) {
        image.createFromPointCloud(cloud, pcl::deg2rad(0.5f), pcl::deg2rad(360.0f), pcl::deg2rad(180.0f), Eigen::Affine3f::Identity(),
                                   pcl::RangeImage::LASER_FRAME, 0.0f, 0.0f, 0);
        benchmark::DoNotOptimize(image.points.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
}
BENCHMARK(BM_Pcl_RangeImage)->Unit(benchmark::kMillisecond);

void BM_Ours_Triangulate(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(triangulate(grid()));
}
BENCHMARK(BM_Ours_Triangulate)->Unit(benchmark::kMillisecond);

void BM_Pcl_OrganizedFastMesh(benchmark::State& state) {
    const auto cloud = organized_cloud();
    for (auto _ : state) {
        pcl::OrganizedFastMesh<pcl::PointXYZ> mesher;
        mesher.setInputCloud(cloud);
        mesher.setTriangulationType(pcl::OrganizedFastMesh<pcl::PointXYZ>::TRIANGLE_ADAPTIVE_CUT);
        mesher.setMaxEdgeLength(0.05f, 0.0f, 0.05f);  // 5 cm + 5% of the range, like ours
        std::vector<pcl::Vertices> polygons;
        mesher.reconstruct(polygons);
        benchmark::DoNotOptimize(polygons);
    }
}
BENCHMARK(BM_Pcl_OrganizedFastMesh)->Unit(benchmark::kMillisecond);

void BM_Ours_MeanFilter(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(mean_filter(grid()));
}
BENCHMARK(BM_Ours_MeanFilter)->Unit(benchmark::kMillisecond);

void BM_Pcl_FastBilateralFilter(benchmark::State& state) {
    const auto cloud = organized_cloud();
    for (auto _ : state) {
        pcl::FastBilateralFilter<pcl::PointXYZ> filter;
        filter.setInputCloud(cloud);
        filter.setSigmaS(3.0f);
        filter.setSigmaR(0.04f);
        pcl::PointCloud<pcl::PointXYZ> out;
        filter.filter(out);
        benchmark::DoNotOptimize(out);
    }
}
BENCHMARK(BM_Pcl_FastBilateralFilter)->Unit(benchmark::kMillisecond);

// --- Registration: a simulated pair 0.3 m / 10 deg apart in room A, 1 cm noise. ---

using benchmarks::pair;
using benchmarks::report_error;

// End to end from the triangulated images (normals come from the grid with the mesh).
void BM_Ours_Icp(benchmark::State& state) { benchmarks::run_ours_icp(state); }
BENCHMARK(BM_Ours_Icp)->Unit(benchmark::kMillisecond);

// The same with the finest level's pairs weighted by their inverse variance.
void BM_Ours_IcpInverseVariance(benchmark::State& state) { benchmarks::run_ours_icp_inverse_variance(state); }
BENCHMARK(BM_Ours_IcpInverseVariance)->Unit(benchmark::kMillisecond);

pcl::PointCloud<pcl::PointNormal>::Ptr pcl_cloud(const ScanMesh& mesh, double voxel_m) {
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        pcl::PointNormal p;
        p.x = mesh.vertices[v].x(), p.y = mesh.vertices[v].y(), p.z = mesh.vertices[v].z();
        p.normal_x = mesh.normals[v].x(), p.normal_y = mesh.normals[v].y(), p.normal_z = mesh.normals[v].z();
        cloud->push_back(p);
    }
    if (voxel_m <= 0) return cloud;
    pcl::VoxelGrid<pcl::PointNormal> grid;
    grid.setInputCloud(cloud);
    grid.setLeafSize(voxel_m, voxel_m, voxel_m);
    auto out = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
    grid.filter(*out);
    return out;
}

// PCL point-to-plane ICP, given our grid normals (so its time excludes normal estimation), on
// 5 cm voxels (arg 5) or at full resolution (arg 0).
void BM_Pcl_IcpPointToPlane(benchmark::State& state) {
    pair();
    const double voxel = state.range(0) / 100.0;
    Eigen::Isometry3d estimate;
    for (auto _ : state) {
        auto target = pcl_cloud(pair().target, voxel), source = pcl_cloud(pair().source, voxel);
        pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
        icp.setInputTarget(target);
        icp.setInputSource(source);
        icp.setMaxCorrespondenceDistance(0.3);
        icp.setMaximumIterations(50);
        icp.setTransformationEpsilon(1e-8);
        pcl::PointCloud<pcl::PointNormal> aligned;
        icp.align(aligned);
        estimate = Eigen::Isometry3d(icp.getFinalTransformation().cast<double>());
    }
    report_error(state, estimate);
}
BENCHMARK(BM_Pcl_IcpPointToPlane)->Arg(5)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);

// PCL GICP end to end (downsampling and its own covariances) on one pair.
Eigen::Isometry3d pcl_gicp(const benchmarks::Pair& p, double voxel) {
    auto to_xyz = [](const pcl::PointCloud<pcl::PointNormal>& in) {
        auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
        for (const auto& q : in) out->push_back({q.x, q.y, q.z});
        return out;
    };
    auto target = to_xyz(*pcl_cloud(p.target, voxel));
    auto source = to_xyz(*pcl_cloud(p.source, voxel));
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    gicp.setInputTarget(target);
    gicp.setInputSource(source);
    gicp.setMaxCorrespondenceDistance(0.3);
    gicp.setMaximumIterations(50);
    pcl::PointCloud<pcl::PointXYZ> aligned;
    gicp.align(aligned);
    return Eigen::Isometry3d(gicp.getFinalTransformation().cast<double>());
}

void BM_Pcl_Gicp(benchmark::State& state) {
    pair();
    const double voxel = state.range(0) / 100.0;
    Eigen::Isometry3d estimate;
    for (auto _ : state) estimate = pcl_gicp(pair(), voxel);
    report_error(state, estimate);
}
BENCHMARK(BM_Pcl_Gicp)->Arg(5)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);

// The errors over eight noise seeds of the same places (time: all eight pairs).
// Arg 1: ours as it is; arg 0: geometry only (no remission term), what the remission costs here;
// args 3 and 2: the same with the finest level's pairs weighted by their inverse variance.
void BM_ErrorOverSeeds_Ours(benchmark::State& state) {
    const auto& pairs = benchmarks::pairs_over_noise_seeds();
    IcpParams params;
    if (state.range(0) >= 2) params.finest_weighting = SurfelWeighting::InverseVariance;
    if (state.range(0) % 2 == 0) {
        params.lambda_remission_m2 = 0;
        params.remission_residual_weight = params.finest_remission_residual_weight = 0;
    }
    std::vector<Eigen::Isometry3d> estimates;
    for (auto _ : state) {
        estimates.clear();
        for (const auto& p : pairs) {
            estimates.push_back(register_icp(surfels_from_mesh(p.target), surfels_from_mesh(p.source),
                                             Eigen::Isometry3d::Identity(), params)
                                    .T_target_source);
        }
    }
    benchmarks::report_errors_over_seeds(state, estimates);
}
BENCHMARK(BM_ErrorOverSeeds_Ours)->Arg(1)->Arg(0)->Arg(3)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ErrorOverSeeds_PclGicp(benchmark::State& state) {
    const auto& pairs = benchmarks::pairs_over_noise_seeds();
    const double voxel = state.range(0) / 100.0;
    std::vector<Eigen::Isometry3d> estimates;
    for (auto _ : state) {
        estimates.clear();
        for (const auto& p : pairs) estimates.push_back(pcl_gicp(p, voxel));
    }
    benchmarks::report_errors_over_seeds(state, estimates);
}
BENCHMARK(BM_ErrorOverSeeds_PclGicp)->Arg(5)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> registration_peers = {"BM_Pcl_IcpPointToPlane", "BM_Pcl_Gicp"};
    const std::vector<std::string> seed_peers = {"BM_ErrorOverSeeds_PclGicp"};
    return nbv::benchmarks::run_with_peer_ratios(
        argc, argv,
        {{"BM_Ours_Triangulate", {"BM_Pcl_OrganizedFastMesh"}},
         {"BM_Ours_MeanFilter", {"BM_Pcl_FastBilateralFilter"}},
         {"BM_Ours_Icp", registration_peers},
         {"BM_Ours_IcpInverseVariance", registration_peers},
         {"BM_ErrorOverSeeds_Ours/1/iterations:1", seed_peers},
         {"BM_ErrorOverSeeds_Ours/3/iterations:1", seed_peers}});
}
