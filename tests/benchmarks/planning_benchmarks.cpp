// The planner's hot paths: the attributed grid's update for one depth image.
#include <benchmark/benchmark.h>

#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"
#include "registration_pair.hpp"

namespace {

using namespace nbv;

// One image of the benchmarks' pair (about 50k points) projected into a grid that already holds
// the other, then the indirect attributes recomputed over the whole grid (5 cm cells).
void BM_GridAddImage(benchmark::State& state) {
    const auto& pair = benchmarks::pair();
    const RobotDescription robot;
    const Eigen::Isometry3d T_world_a = Pose2{2.0, 3.3, 0.5}.to_isometry() * robot.T_robot_scanner;
    AttributedGrid base;
    base.add_points(pair.target.vertices, T_world_a);
    for (auto _ : state) {
        AttributedGrid grid = base;
        grid.add_points(pair.source.vertices, T_world_a * pair.truth);
        grid.update_indirect();
        benchmark::DoNotOptimize(grid);
    }
    state.counters["cells"] = base.cols() * base.rows();
}
BENCHMARK(BM_GridAddImage)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
