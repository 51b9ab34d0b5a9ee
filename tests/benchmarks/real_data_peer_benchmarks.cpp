// The real pairs (real_pairs.hpp) by ours and PCL: the PCL tutorial's room scans from its guess
// by PCL point-to-point ICP and PCL NDT (the tutorial's settings); the 3DTK corridor by PCL GICP
// (5 cm voxels, pairs within 0.3 m). Also reading a compressed PCD and normals without a grid.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/approximate_voxel_grid.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include "nbv/engine/registration/icp.hpp"
#include "pcl_gicp.hpp"
#include "peer_ratios.hpp"
#include "real_pairs.hpp"

namespace {

using namespace nbv;
using namespace nbv::benchmarks;

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3f>& points) {
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& q : points) cloud->push_back({q.x(), q.y(), q.z()});
    return cloud;
}

// End to end from the points: normals, pyramid and registration.
void BM_Room_Ours(benchmark::State& state) { run_ours_on_room(state); }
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


// The recorded poses themselves, for reference.
void BM_Corridor_Recorded(benchmark::State& state) {
    const CorridorPair& pair = corridor().at(static_cast<std::size_t>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(pair.recorded);
    report_corridor(state, pair, pair.recorded, nullptr);
}
BENCHMARK(BM_Corridor_Recorded)->Arg(0)->Arg(1)->Iterations(1);

void BM_Corridor_Ours(benchmark::State& state) { run_ours_on_corridor(state); }
BENCHMARK(BM_Corridor_Ours)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Corridor_PclGicp(benchmark::State& state) {
    const auto index = static_cast<std::size_t>(state.range(0));
    const CorridorPair& pair = corridor().at(index);
    Eigen::Isometry3d T = pair.recorded;
    for (auto _ : state) {
        const benchmarks::GicpRun run = benchmarks::run_pcl_gicp(pair.target.points, pair.source.points, pair.recorded);
        T = run.T_target_source;
        state.counters["converged"] = run.converged;
    }
    const bool have_ours = corridor_ours().size() > index;
    report_corridor(state, pair, T, have_ours ? &corridor_ours()[index] : nullptr);
}
BENCHMARK(BM_Corridor_PclGicp)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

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

// The noise measured in a cloud for the acceptance (every fourth point's neighbourhood): once
// per image in a mission, beside its normals.
void BM_SurfaceNoise_Ours(benchmark::State& state) {
    const RoomPair& p = room();
    for (auto _ : state) benchmark::DoNotOptimize(surface_noise_m(p.target.points));
}
BENCHMARK(BM_SurfaceNoise_Ours)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    return nbv::benchmarks::run_with_peer_ratios(
        argc, argv,
        {{"BM_Room_Ours/iterations:3", {"BM_Room_Pcl"}},
         {"BM_Corridor_Ours/0/iterations:1", {"BM_Corridor_PclGicp/0/"}},
         {"BM_Corridor_Ours/1/iterations:1", {"BM_Corridor_PclGicp/1/"}},
         {"BM_ReadPcdCompressed_Ours", {"BM_ReadPcdCompressed_Pcl"}},
         {"BM_Normals_Ours", {"BM_Normals_Pcl"}}});
}
