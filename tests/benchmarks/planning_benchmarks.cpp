// The planner's hot paths: the attributed grid's update for one depth image.
#include <benchmark/benchmark.h>

#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/planning/doors.hpp"
#include "nbv/engine/planning/view_rating.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"
#include "building_grid.hpp"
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

// The built-in building scanned from six places (its three rooms and the corridor, true poses):
// every candidate cell rated with 720 beams and 72 orientations.
const AttributedGrid& building_grid() {
    static const AttributedGrid grid = testing::builtin_building_grid();
    return grid;
}

void BM_RateAllViews(benchmark::State& state) {
    const AttributedGrid& grid = building_grid();
    ViewRatings r;
    for (auto _ : state) r = rate_views(grid);
    state.counters["candidates"] = static_cast<double>(r.candidates);
    state.counters["cells"] = grid.cols() * grid.rows();
}
BENCHMARK(BM_RateAllViews)->Unit(benchmark::kMillisecond);

// Door extraction on the same grid; the counter says how many were found (the building has 3).
void BM_FindDoors(benchmark::State& state) {
    const AttributedGrid& grid = building_grid();
    std::vector<Door> doors;
    for (auto _ : state) doors = find_doors(grid);
    state.counters["doors"] = static_cast<double>(doors.size());
}
BENCHMARK(BM_FindDoors)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
