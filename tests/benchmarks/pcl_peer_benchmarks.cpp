// Peers for the acquisition benchmarks, on the same simulated depth image as ours:
//   PCL's OrganizedFastMesh (triangulation of an organized cloud through its grid), and
//   PCL's FastBilateralFilter (edge-preserving smoothing of an organized cloud).
// Kept apart from acquisition_benchmarks.cpp so that PCL's heavy headers compile once.
#include <benchmark/benchmark.h>
#include <pcl/filters/fast_bilateral.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/surface/organized_fast_mesh.h>

#include <limits>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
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
        DepthImage image = sim.scanner().acquire();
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

}  // namespace

BENCHMARK_MAIN();
