// The planner's hot paths: the attributed grid's update for one depth image, the rating of all
// views, doors, paths, and one whole exploration of the built-in building (simulation,
// acquisition, registration and planning), for both planners.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "nbv/drivers/sim/model_evaluation.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/exploration/frontier_planner.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/planning/attributed_grid.hpp"
#include "nbv/engine/planning/grid_path.hpp"
#include "nbv/engine/planning/doors.hpp"
#include "nbv/engine/planning/view_rating.hpp"
#include "nbv/engine/registration/surfel_cloud.hpp"
#include "building_grid.hpp"
#include "registration_pair.hpp"
#include "test_worlds.hpp"

namespace {

using namespace nbv;

// One image of the benchmarks' pair (about 50k points) projected into a grid that already holds
// the other, then the indirect attributes recomputed over the whole grid (5 cm cells). Argument
// 1: with the free floor under the image's floor beams too (what the mission does per image).
void BM_GridAddImage(benchmark::State& state) {
    const auto& pair = benchmarks::pair();
    const RobotDescription robot;
    const Eigen::Isometry3d T_world_a = Pose2{2.0, 3.3, 0.5}.to_isometry() * robot.T_robot_scanner;
    const bool free_floor = state.range(0) == 1;
    const auto add = [&](AttributedGrid& grid, const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T) {
        if (free_floor) grid.add_image(points, T);
        else grid.add_points(points, T);
    };
    AttributedGrid base;
    add(base, pair.target.vertices, T_world_a);
    for (auto _ : state) {
        AttributedGrid grid = base;
        add(grid, pair.source.vertices, T_world_a * pair.truth);
        grid.update_indirect();
        benchmark::DoNotOptimize(grid);
    }
    state.counters["cells"] = base.cols() * base.rows();
}
BENCHMARK(BM_GridAddImage)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The built-in building scanned from six places (its three rooms and the corridor, true poses):
// every candidate cell rated with 720 beams and 72 orientations.
const AttributedGrid& building_grid() {
    static const AttributedGrid grid = testing::builtin_building_grid();
    return grid;
}

// Arg 0: the paper's G over a full turn (RatingParams' defaults); arg 1: what the mission's
// ExploreFloor rates (a 180 deg window, each window's registrability from the wall normals).
void BM_RateAllViews(benchmark::State& state) {
    const AttributedGrid& grid = building_grid();
    const RatingParams params = state.range(0) == 0 ? RatingParams{} : NbvParams{}.floor_rating;
    ViewRatings r;
    for (auto _ : state) r = rate_views(grid, params);
    state.counters["candidates"] = static_cast<double>(r.candidates);
    state.counters["cells"] = grid.cols() * grid.rows();
}
BENCHMARK(BM_RateAllViews)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Door extraction on the same grid; the counter says how many were found (the building has 3).
void BM_FindDoors(benchmark::State& state) {
    const AttributedGrid& grid = building_grid();
    std::vector<Door> doors;
    for (auto _ : state) doors = find_doors(grid);
    state.counters["doors"] = static_cast<double>(doors.size());
}
BENCHMARK(BM_FindDoors)->Unit(benchmark::kMillisecond);

// A path planner for the building's grid (clearance field, passable cells) and the costs to every
// cell from room A: what each view choice needs.
void BM_PathCostsFromRoomA(benchmark::State& state) {
    const AttributedGrid& grid = building_grid();
    const Eigen::Vector2i start = *grid.cell_of({2.0, 3.3});
    for (auto _ : state) {
        const PathPlanner planner(grid);
        benchmark::DoNotOptimize(planner.costs_from(start));
    }
}
BENCHMARK(BM_PathCostsFromRoomA)->Unit(benchmark::kMillisecond);

// One whole exploration from room A to Finished, as `station explore` runs it (wall time; the
// counters give images, path, mission time and the wall time per image). Argument 0: without
// the map's pose graph (MapGraphParams::enabled), the cost of the graph per image.
template <typename Planner>
void BM_Exploration(benchmark::State& state) {
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const RobotDescription robot;
    for (auto _ : state) {
        drivers::SimulatedRobot sim(world, {4.6, 4.0, 0.0}, robot);
        Planner planner;
        MissionParams params;
        params.max_scans = 90;
        params.map.graph.enabled = state.range(0) == 1;
        Mission mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params);
        const auto start = std::chrono::steady_clock::now();
        mission.run();
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        state.counters["images"] = static_cast<double>(mission.map().size());
        state.counters["path_m"] = mission.path_length_m();
        state.counters["mission_min"] = mission.mission_time_s() / 60.0;
        state.counters["s_per_image"] = wall_s / std::max<std::size_t>(1, mission.map().size());
    }
}
BENCHMARK_TEMPLATE(BM_Exploration, NbvPlanner)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_Exploration, FrontierPlanner)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1);

// `station evaluate`'s measure of a model against the built-in building: four images of room A
// (about 200k points) shifted along x by the argument in cm. 0: a good map, every point near
// the surface; 30: a broken one, most points beyond the 10 cm outlier distance.
void BM_EvaluateModel(benchmark::State& state) {
    const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    const RobotDescription robot;
    std::vector<Eigen::Vector3f> model;
    for (const Pose2& pose : {Pose2{2.0, 3.3, 0.5}, Pose2{4.6, 4.0, 0.0}, Pose2{3.0, 2.0, 2.0}, Pose2{1.5, 4.5, -1.0}}) {
        drivers::SimulatedRobot sim(world, pose, robot);
        const Eigen::Isometry3f T = (pose.to_isometry() * robot.T_robot_scanner).cast<float>();
        const Eigen::Vector3f shift(static_cast<float>(state.range(0)) / 100.0f, 0.0f, 0.0f);
        for (const auto& p : process_depth_image(sim.scanner().acquire().image, sim.camera().capture(), robot).mesh.vertices) {
            model.push_back(T * p + shift);
        }
    }
    for (auto _ : state) {
        const drivers::ModelEvaluation e = drivers::evaluate_model(world, model, {4.6, 4.0, 0.0});
        state.counters["beyond_10cm"] = e.share_beyond_outlier;
    }
    state.counters["points"] = static_cast<double>(model.size());
}
BENCHMARK(BM_EvaluateModel)->Arg(0)->Arg(30)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
