// Open3D's point-to-plane and colored ICP on the registration benchmarks' pair, end to end from
// the points: voxel downsampling, normal estimation (hybrid KD-tree search) and registration.
// Built only where libopen3d-dev is installed (an optional, benchmark-only dependency).
#include <benchmark/benchmark.h>
#include <open3d/Open3D.h>

#include "nbv/engine/registration/icp.hpp"
#include "peer_ratios.hpp"
#include "registration_pair.hpp"

namespace {

using namespace nbv;
using benchmarks::pair;
using benchmarks::report_error;

std::shared_ptr<open3d::geometry::PointCloud> cloud_of(const ScanMesh& mesh) {
    auto cloud = std::make_shared<open3d::geometry::PointCloud>();
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        cloud->points_.push_back(mesh.vertices[v].cast<double>());
        cloud->colors_.emplace_back(mesh.colors[v][0] / 255.0, mesh.colors[v][1] / 255.0,
                                    mesh.colors[v][2] / 255.0);
    }
    return cloud;
}

enum class Method { PointToPlane, Colored };

// Arg: voxel size in cm (0: full resolution). Normals within 2 voxels (10 cm at full
// resolution), at most 30 neighbours; pairs within 0.3 m, at most 50 iterations.
template <Method method>
void BM_Open3d(benchmark::State& state) {
    namespace reg = open3d::pipelines::registration;
    pair();
    const double voxel = state.range(0) / 100.0;
    const auto target0 = cloud_of(pair().target), source0 = cloud_of(pair().source);
    Eigen::Isometry3d estimate;
    for (auto _ : state) {
        auto target = voxel > 0 ? target0->VoxelDownSample(voxel) : target0;
        auto source = voxel > 0 ? source0->VoxelDownSample(voxel) : source0;
        const double radius = voxel > 0 ? 2 * voxel : 0.1;
        target->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(radius, 30));
        source->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(radius, 30));
        const reg::ICPConvergenceCriteria criteria(1e-6, 1e-6, 50);
        const auto result =
            method == Method::PointToPlane
                ? reg::RegistrationICP(*source, *target, 0.3, Eigen::Matrix4d::Identity(),
                                       reg::TransformationEstimationPointToPlane(), criteria)
                : reg::RegistrationColoredICP(*source, *target, 0.3, Eigen::Matrix4d::Identity(),
                                              reg::TransformationEstimationForColoredICP(), criteria);
        estimate.matrix() = result.transformation_;
    }
    report_error(state, estimate);
}
void BM_Open3d_PointToPlane(benchmark::State& state) { BM_Open3d<Method::PointToPlane>(state); }
void BM_Open3d_ColoredIcp(benchmark::State& state) { BM_Open3d<Method::Colored>(state); }
BENCHMARK(BM_Open3d_PointToPlane)->Arg(5)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Open3d_ColoredIcp)->Arg(5)->Arg(0)->Unit(benchmark::kMillisecond);

// Ours on the same pair, in the same run, for the ratio.
void BM_Ours_Icp(benchmark::State& state) { benchmarks::run_ours_icp(state); }
BENCHMARK(BM_Ours_Icp)->Unit(benchmark::kMillisecond);

// The same with the finest level's pairs weighted by their inverse variance.
void BM_Ours_IcpInverseVariance(benchmark::State& state) { benchmarks::run_ours_icp_inverse_variance(state); }
BENCHMARK(BM_Ours_IcpInverseVariance)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    return nbv::benchmarks::run_with_peer_ratios(
        argc, argv, {{"BM_Ours_Icp", {"BM_Open3d"}}, {"BM_Ours_IcpInverseVariance", {"BM_Open3d"}}});
}
