// The PCL tutorial's two real room scans (../shared/data/pcl_room), aligned from the tutorial's
// guess by ours, PCL point-to-point ICP and PCL NDT (the tutorial's settings). There is no
// surveyed truth: each benchmark reports the share of overlapping source points within 5 cm of
// the target surface and its distance to our result (agreement between independent methods).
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

#include "cloud_metrics.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/point_normals.hpp"
#include "pcl_gicp.hpp"
#include "peer_ratios.hpp"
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

// The rotation angle of T, well defined near the identity too.
double angle_deg(const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    return rad_to_deg(2 * std::atan2(q.vec().norm(), std::abs(q.w())));
}

void report(benchmark::State& state, const Eigen::Isometry3d& T) {
    const RoomPair& p = room();
    const auto share = testing::share_near_surface(p.target_surfels, p.source_surfels, T, 0.05, 0.5);
    const Eigen::Isometry3d d = ours_result().inverse() * T;
    state.counters["share_5cm"] = share.share();
    state.counters["vs_ours_cm"] = 100 * d.translation().norm();
    state.counters["vs_ours_deg"] = angle_deg(d);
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

// The 3DTK corridor (../shared/data/3dtk_corridor): each scan onto the one before, from the
// recorded relative pose, by ours and by PCL GICP (5 cm voxels, pairs within 0.3 m). The
// counters give each result's correction of the recorded pose (translation, angle, and its
// pitch: the rotation about the scan's y axis, ours) and the distance between the two results.
struct CorridorPair {
    drivers::RecordedScan target, source;
    SurfelCloud target_surfels, source_surfels;  // for the metric only
    Eigen::Isometry3d recorded = Eigen::Isometry3d::Identity();  // T_target_source
};

// Surfels of a 3DTK scan: normals from the cell moments within 0.15 m (as the test does).
SurfelCloud corridor_surfels(const std::vector<Eigen::Vector3f>& points) {
    NormalEstimationParams normals;
    normals.radius_m = 0.15;
    return surfels_from_points(points, {}, {}, {}, Eigen::Vector3f::Zero(), normals);
}

const std::vector<CorridorPair>& corridor() {
    static const std::vector<CorridorPair> pairs = [] {
        const auto dir = testing::shared_data_dir() / "3dtk_corridor";
        std::vector<drivers::RecordedScan> scans;
        for (const char* name : {"scan000.3d", "scan001.3d", "scan002.3d"})
            scans.push_back(drivers::read_3dtk_scan(dir / name));
        std::vector<CorridorPair> out;
        for (std::size_t i = 1; i < scans.size(); ++i) {
            CorridorPair p;
            p.target = scans[i - 1], p.source = scans[i];
            p.target_surfels = corridor_surfels(p.target.points);
            p.source_surfels = corridor_surfels(p.source.points);
            p.recorded = scans[i - 1].T_map_scan->inverse() * *scans[i].T_map_scan;
            out.push_back(std::move(p));
        }
        return out;
    }();
    return pairs;
}

std::vector<Eigen::Isometry3d>& corridor_ours() {
    static std::vector<Eigen::Isometry3d> results;
    return results;
}

void report_corridor(benchmark::State& state, const CorridorPair& pair, const Eigen::Isometry3d& T,
                     const Eigen::Isometry3d* ours) {
    const Eigen::Isometry3d correction = pair.recorded.inverse() * T;
    state.counters["corr_cm"] = 100 * correction.translation().norm();
    state.counters["corr_deg"] = angle_deg(correction);
    // Pitch of the scan relative to the one before (about y, ours), recorded and registered.
    const auto pitch_deg = [](const Eigen::Isometry3d& X) {
        return rad_to_deg(std::asin(std::clamp(-X.linear()(2, 0), -1.0, 1.0)));
    };
    state.counters["pitch_deg"] = pitch_deg(T);
    state.counters["pitch_rec_deg"] = pitch_deg(pair.recorded);
    auto share = testing::share_near_surface(pair.target_surfels, pair.source_surfels, T, 0.05, 0.3);
    state.counters["share_5cm"] = share.share();
    state.counters["median_mm"] = 1000 * share.median_m();
    // The same for the floor and ceiling and for the walls alone: where a wrong pitch shows.
    for (const auto kind : {testing::SurfaceKind::FloorAndCeiling, testing::SurfaceKind::Walls}) {
        const SurfelCloud part = testing::surfaces_of_kind(pair.source_surfels, T, kind);
        auto s = testing::share_near_surface(pair.target_surfels, part, T, 0.05, 0.3);
        state.counters[kind == testing::SurfaceKind::Walls ? "walls_mm" : "floor_mm"] = 1000 * s.median_m();
    }
    if (ours != nullptr) {
        const Eigen::Isometry3d d = ours->inverse() * T;
        state.counters["vs_ours_cm"] = 100 * d.translation().norm();
        state.counters["vs_ours_deg"] = angle_deg(d);
    }
}

// The recorded poses themselves, for reference.
void BM_Corridor_Recorded(benchmark::State& state) {
    const CorridorPair& pair = corridor().at(static_cast<std::size_t>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(pair.recorded);
    report_corridor(state, pair, pair.recorded, nullptr);
}
BENCHMARK(BM_Corridor_Recorded)->Arg(0)->Arg(1)->Iterations(1);

void BM_Corridor_Ours(benchmark::State& state) {
    const CorridorPair& pair = corridor().at(static_cast<std::size_t>(state.range(0)));
    IcpParams params;
    params.max_rms_m = 0.05;  // an older SICK scanner: about 3 cm RMS between real scans
    IcpResult r;
    for (auto _ : state) {
        r = register_icp(corridor_surfels(pair.target.points), corridor_surfels(pair.source.points),
                         pair.recorded, params);
    }
    corridor_ours().resize(corridor().size());
    corridor_ours()[static_cast<std::size_t>(state.range(0))] = r.T_target_source;
    state.counters["converged"] = r.converged;
    report_corridor(state, pair, r.T_target_source, nullptr);
}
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
