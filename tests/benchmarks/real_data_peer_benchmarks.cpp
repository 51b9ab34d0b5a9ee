// The PCL tutorial's two real room scans (../shared/data/pcl_room), aligned from the tutorial's
// guess by ours, PCL point-to-point ICP and PCL NDT (the tutorial's settings). There is no
// surveyed truth: each benchmark reports the share of overlapping source points within 5 cm of
// the target surface and its distance to our result (agreement between independent methods).
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/approximate_voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include "cloud_metrics.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/point_normals.hpp"
#include "test_worlds.hpp"

namespace {

using namespace nbv;

struct RoomPair {
    drivers::RecordedScan target, source;
    SurfelCloud target_surfels, source_surfels;  // for the metric only
    Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
};

const RoomPair& room() {
    static const RoomPair pair = [] {
        RoomPair p;
        const auto dir = testing::shared_data_dir() / "pcl_room";
        p.target = drivers::read_pcd(dir / "room_scan1.pcd");
        p.source = drivers::read_pcd(dir / "room_scan2.pcd");
        p.target_surfels = surfels_from_points(p.target.points, {}, {}, {}, Eigen::Vector3f::Zero());
        p.source_surfels = surfels_from_points(p.source.points, {}, {}, {}, Eigen::Vector3f::Zero());
        p.guess.linear() = Eigen::AngleAxisd(0.6931, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        p.guess.translation() = Eigen::Vector3d(1.79387, 0.720047, 0);
        return p;
    }();
    return pair;
}

Eigen::Isometry3d& ours_result() {
    static Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    return T;
}

void report(benchmark::State& state, const Eigen::Isometry3d& T) {
    const RoomPair& p = room();
    const auto share = testing::share_near_surface(p.target_surfels, p.source_surfels, T, 0.05, 0.5);
    const Eigen::Isometry3d d = ours_result().inverse() * T;
    state.counters["share_5cm"] = share.share();
    state.counters["vs_ours_cm"] = 100 * d.translation().norm();
    state.counters["vs_ours_deg"] = rad_to_deg(Eigen::AngleAxisd(d.linear()).angle());
}

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3f>& points) {
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& q : points) cloud->push_back({q.x(), q.y(), q.z()});
    return cloud;
}

// End to end from the points: normals, pyramid and registration.
void BM_Room_Ours(benchmark::State& state) {
    const RoomPair& p = room();
    IcpResult r;
    for (auto _ : state) {
        const SurfelCloud t = surfels_from_points(p.target.points, {}, {}, {}, Eigen::Vector3f::Zero());
        const SurfelCloud s = surfels_from_points(p.source.points, {}, {}, {}, Eigen::Vector3f::Zero());
        r = register_icp(t, s, p.guess);
    }
    ours_result() = r.T_target_source;
    state.counters["converged"] = r.converged;
    report(state, r.T_target_source);
}
BENCHMARK(BM_Room_Ours)->Unit(benchmark::kMillisecond)->Iterations(3);

// The NDT tutorial: source filtered by a 0.2 m approximate voxel grid, resolution 1 m, step 0.1,
// epsilon 0.01, 35 iterations.
void BM_Room_PclNdt(benchmark::State& state) {
    const RoomPair& p = room();
    const auto target = to_pcl(p.target.points), source = to_pcl(p.source.points);
    Eigen::Isometry3d T = p.guess;
    for (auto _ : state) {
        pcl::PointCloud<pcl::PointXYZ>::Ptr filtered(new pcl::PointCloud<pcl::PointXYZ>);
        pcl::ApproximateVoxelGrid<pcl::PointXYZ> grid;
        grid.setLeafSize(0.2f, 0.2f, 0.2f);
        grid.setInputCloud(source);
        grid.filter(*filtered);
        pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
        ndt.setTransformationEpsilon(0.01);
        ndt.setStepSize(0.1);
        ndt.setResolution(1.0);
        ndt.setMaximumIterations(35);
        ndt.setInputSource(filtered);
        ndt.setInputTarget(target);
        pcl::PointCloud<pcl::PointXYZ> aligned;
        ndt.align(aligned, p.guess.matrix().cast<float>());
        T.matrix() = ndt.getFinalTransformation().cast<double>();
    }
    report(state, T);
}
BENCHMARK(BM_Room_PclNdt)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Room_PclIcp(benchmark::State& state) {
    const RoomPair& p = room();
    const auto target = to_pcl(p.target.points), source = to_pcl(p.source.points);
    Eigen::Isometry3d T = p.guess;
    for (auto _ : state) {
        pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
        icp.setMaxCorrespondenceDistance(0.5);
        icp.setMaximumIterations(100);
        icp.setTransformationEpsilon(1e-8);
        icp.setInputSource(source);
        icp.setInputTarget(target);
        pcl::PointCloud<pcl::PointXYZ> aligned;
        icp.align(aligned, p.guess.matrix().cast<float>());
        T.matrix() = icp.getFinalTransformation().cast<double>();
    }
    report(state, T);
}
BENCHMARK(BM_Room_PclIcp)->Unit(benchmark::kMillisecond)->Iterations(1);

// Reading a 112k-point binary_compressed PCD file: ours against PCL's reader.
void BM_ReadPcdCompressed_Ours(benchmark::State& state) {
    const auto path = testing::shared_data_dir() / "pcl_room" / "room_scan1.pcd";
    for (auto _ : state) benchmark::DoNotOptimize(drivers::read_pcd(path));
}
BENCHMARK(BM_ReadPcdCompressed_Ours)->Unit(benchmark::kMillisecond);

void BM_ReadPcdCompressed_Pcl(benchmark::State& state) {
    const auto path = testing::shared_data_dir() / "pcl_room" / "room_scan1.pcd";
    for (auto _ : state) {
        pcl::PointCloud<pcl::PointXYZ> cloud;
        pcl::io::loadPCDFile(path.string(), cloud);
        benchmark::DoNotOptimize(cloud);
    }
}
BENCHMARK(BM_ReadPcdCompressed_Pcl)->Unit(benchmark::kMillisecond);

// Normals of a 112k-point cloud without a grid: ours (cell moments, 0.15 m) against PCL's
// NormalEstimation with a KD-tree radius search of 0.15 m.
void BM_Normals_Ours(benchmark::State& state) {
    const RoomPair& p = room();
    for (auto _ : state) benchmark::DoNotOptimize(estimate_normals(p.target.points, Eigen::Vector3f::Zero()));
}
BENCHMARK(BM_Normals_Ours)->Unit(benchmark::kMillisecond);

void BM_Normals_Pcl(benchmark::State& state) {
    const auto cloud = to_pcl(room().target.points);
    for (auto _ : state) {
        pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
        ne.setInputCloud(cloud);
        ne.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
        ne.setRadiusSearch(0.15);
        pcl::PointCloud<pcl::Normal> normals;
        ne.compute(normals);
        benchmark::DoNotOptimize(normals);
    }
}
BENCHMARK(BM_Normals_Pcl)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
