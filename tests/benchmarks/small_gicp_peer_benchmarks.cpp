// small_gicp (../shared/peers/small_gicp, the fastest CPU registration library we know) against
// ours, end to end from the points, on one and on two threads (the Arg), in the same run:
// - the simulated room pair (registration_pair.hpp, truth known): the error of each result, and
//   over eight noise seeds the mean error;
// - the real pairs (real_pairs.hpp): the room scans from the tutorial's guess, the 3DTK corridor
//   from the recorded poses (judged by their floors and walls: there is no truth).
// small_gicp: `align` with 5 cm downsampling, covariances from 10 neighbours, a k-d tree, GICP
// (and point-to-plane ICP), its default 1 m correspondence distance and 20 iterations.
// Built only where small_gicp is installed (NBV_SMALL_GICP_DIR): a benchmark peer, never linked
// by the product.
#include <benchmark/benchmark.h>

#include <small_gicp/registration/registration_helper.hpp>

#include "nbv/engine/registration/icp.hpp"
#include "peer_ratios.hpp"
#include "real_pairs.hpp"
#include "registration_pair.hpp"

namespace {

using namespace nbv;
using namespace nbv::benchmarks;

int threads_of(const benchmark::State& state) { return static_cast<int>(state.range(0)); }

std::vector<Eigen::Vector3f> vertices_of(const ScanMesh& mesh) { return mesh.vertices; }

Eigen::Isometry3d small_gicp_align(const std::vector<Eigen::Vector3f>& target,
                                   const std::vector<Eigen::Vector3f>& source,
                                   const Eigen::Isometry3d& guess, int threads,
                                   small_gicp::RegistrationSetting::RegistrationType type) {
    small_gicp::RegistrationSetting setting;
    setting.type = type;
    setting.downsampling_resolution = 0.05;
    setting.num_threads = threads;
    return small_gicp::align(target, source, guess, setting).T_target_source;
}

IcpParams ours_on(int threads) {
    IcpParams params;
    params.threads = threads;
    return params;
}

// The simulated pair, from the identity (0.3 m and 10 deg off).
void BM_Sim_Ours(benchmark::State& state) { run_ours_icp(state, ours_on(threads_of(state))); }
BENCHMARK(BM_Sim_Ours)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

template <small_gicp::RegistrationSetting::RegistrationType type>
void BM_Sim_SmallGicp(benchmark::State& state) {
    const Pair& p = pair();  // simulated before the clock runs
    const auto target = vertices_of(p.target), source = vertices_of(p.source);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (auto _ : state) {
        T = small_gicp_align(target, source, Eigen::Isometry3d::Identity(), threads_of(state), type);
    }
    report_error(state, T);
}
void BM_Sim_SmallGicpGicp(benchmark::State& s) { BM_Sim_SmallGicp<small_gicp::RegistrationSetting::GICP>(s); }
void BM_Sim_SmallGicpPlaneIcp(benchmark::State& s) { BM_Sim_SmallGicp<small_gicp::RegistrationSetting::PLANE_ICP>(s); }
BENCHMARK(BM_Sim_SmallGicpGicp)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sim_SmallGicpPlaneIcp)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Accuracy over the noise seeds (one pass over the eight pairs, two threads each).
void BM_Seeds_Ours(benchmark::State& state) {
    pairs_over_noise_seeds();  // simulated before the clock runs
    std::vector<Eigen::Isometry3d> estimates;
    for (auto _ : state) {
        estimates.clear();
        for (const Pair& p : pairs_over_noise_seeds()) {
            estimates.push_back(register_icp(surfels_from_mesh(p.target), surfels_from_mesh(p.source),
                                             Eigen::Isometry3d::Identity(), ours_on(2))
                                    .T_target_source);
        }
    }
    report_errors_over_seeds(state, estimates);
}
BENCHMARK(BM_Seeds_Ours)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Seeds_SmallGicpGicp(benchmark::State& state) {
    pairs_over_noise_seeds();
    std::vector<Eigen::Isometry3d> estimates;
    for (auto _ : state) {
        estimates.clear();
        for (const Pair& p : pairs_over_noise_seeds()) {
            estimates.push_back(small_gicp_align(vertices_of(p.target), vertices_of(p.source),
                                                 Eigen::Isometry3d::Identity(), 2,
                                                 small_gicp::RegistrationSetting::GICP));
        }
    }
    report_errors_over_seeds(state, estimates);
}
BENCHMARK(BM_Seeds_SmallGicpGicp)->Unit(benchmark::kMillisecond)->Iterations(1);

// The real room scans from the tutorial's guess (normals estimated: the scans have no grid).
void BM_Room_Ours(benchmark::State& state) { run_ours_on_room(state, ours_on(threads_of(state))); }
BENCHMARK(BM_Room_Ours)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Room_SmallGicpGicp(benchmark::State& state) {
    const RoomPair& p = room();
    Eigen::Isometry3d T = p.guess;
    for (auto _ : state) {
        T = small_gicp_align(p.target.points, p.source.points, p.guess, threads_of(state),
                             small_gicp::RegistrationSetting::GICP);
    }
    report(state, T);
}
BENCHMARK(BM_Room_SmallGicpGicp)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);

// The 3DTK corridor's two pairs (the Arg's first number) from the recorded poses, two threads.
void BM_Corridor_Ours(benchmark::State& state) { run_ours_on_corridor(state, ours_on(2)); }
BENCHMARK(BM_Corridor_Ours)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Corridor_SmallGicpGicp(benchmark::State& state) {
    const auto index = static_cast<std::size_t>(state.range(0));
    const CorridorPair& pair = corridor().at(index);
    Eigen::Isometry3d T = pair.recorded;
    for (auto _ : state) {
        T = small_gicp_align(pair.target.points, pair.source.points, pair.recorded, 2,
                             small_gicp::RegistrationSetting::GICP);
    }
    const bool have_ours = corridor_ours().size() > index;
    report_corridor(state, pair, T, have_ours ? &corridor_ours()[index] : nullptr);
}
BENCHMARK(BM_Corridor_SmallGicpGicp)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
    return nbv::benchmarks::run_with_peer_ratios(
        argc, argv,
        {{"BM_Sim_Ours/1", {"BM_Sim_SmallGicpGicp/1", "BM_Sim_SmallGicpPlaneIcp/1"}},
         {"BM_Sim_Ours/2", {"BM_Sim_SmallGicpGicp/2", "BM_Sim_SmallGicpPlaneIcp/2"}},
         {"BM_Room_Ours/1/iterations:3", {"BM_Room_SmallGicpGicp/1/"}},
         {"BM_Room_Ours/2/iterations:3", {"BM_Room_SmallGicpGicp/2/"}},
         {"BM_Corridor_Ours/0/iterations:1", {"BM_Corridor_SmallGicpGicp/0/"}},
         {"BM_Corridor_Ours/1/iterations:1", {"BM_Corridor_SmallGicpGicp/1/"}}});
}
