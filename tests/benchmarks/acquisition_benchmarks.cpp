// Benchmarks of the acquisition hot paths (figures in docs/PERFORMANCE.md):
//   simulating one 64800-point image with Embree, and filtering plus triangulation of one image.
// Run: build/tests/benchmarks/acquisition_benchmarks
#include <benchmark/benchmark.h>

#include "nbv/drivers/lms/lms2xx_telegram.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/acquisition/pipeline.hpp"
#include "nbv/engine/acquisition/rosi_assembly.hpp"
#include "test_worlds.hpp"

namespace {

using namespace nbv;

const drivers::WorldMesh& building() {
    static const drivers::WorldMesh world = drivers::load_world(testing::builtin_world());
    return world;
}

const Pose2 kPose{3.0, 1.0, 0.3};

void BM_SimulateDepthImage(benchmark::State& state) {
    drivers::SimulatedRobot sim(building(), kPose, RobotDescription{});
    for (auto _ : state) benchmark::DoNotOptimize(sim.scanner().acquire().image);
    state.SetItemsProcessed(state.iterations() * 64800);
}
BENCHMARK(BM_SimulateDepthImage)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SimulateCameraImage(benchmark::State& state) {
    drivers::SimulatedRobot sim(building(), kPose, RobotDescription{});
    for (auto _ : state) benchmark::DoNotOptimize(sim.camera().capture());
}
BENCHMARK(BM_SimulateCameraImage)->Unit(benchmark::kMillisecond)->UseRealTime();

struct Inputs {
    DepthImage image;
    RgbImage camera;
};
const Inputs& inputs() {
    static const Inputs in = [] {
        drivers::SimulatedRobot sim(building(), kPose, RobotDescription{});
        return Inputs{sim.scanner().acquire().image, sim.camera().capture()};
    }();
    return in;
}

void BM_InvalidPoints(benchmark::State& state) {
    const RobotDescription robot;
    for (auto _ : state) {
        DepthImage image = inputs().image;
        benchmark::DoNotOptimize(mark_invalid_points(image, robot));
    }
}
BENCHMARK(BM_InvalidPoints)->Unit(benchmark::kMillisecond);

// The figure: mean filter plus triangulation (with grid normals) of one image.
void BM_FilterAndTriangulate(benchmark::State& state) {
    DepthImage image = inputs().image;
    mark_invalid_points(image, RobotDescription{});
    const PointGrid grid = PointGrid::from_image(image);
    for (auto _ : state) {
        const PointGrid filtered = mean_filter(grid);
        benchmark::DoNotOptimize(triangulate(filtered));
    }
}
BENCHMARK(BM_FilterAndTriangulate)->Unit(benchmark::kMillisecond);

void BM_Colorize(benchmark::State& state) {
    const RobotDescription robot;
    ProcessedScan scan = process_depth_image(inputs().image, RgbImage{}, robot);
    for (auto _ : state) {
        colorize(scan.mesh, inputs().camera, robot.camera, robot.T_scanner_camera);
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_Colorize)->Unit(benchmark::kMillisecond);

void BM_WholePipeline(benchmark::State& state) {
    const RobotDescription robot;
    for (auto _ : state) {
        benchmark::DoNotOptimize(process_depth_image(inputs().image, inputs().camera, robot));
    }
}
BENCHMARK(BM_WholePipeline)->Unit(benchmark::kMillisecond);

// One LMS200 scan line off the serial line: 361 values (180 deg at 0.5 deg) read from the bytes
// (resynchronisation, checksum) and parsed into ranges. A RoSi image is 180 such lines.
void BM_Lms2xxReadLine(benchmark::State& state) {
    std::vector<std::uint16_t> mm(361);
    for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(400 + 19 * i);
    const std::vector<std::uint8_t> bytes = drivers::lms::encode(drivers::lms::measured_values_reply(mm));
    drivers::lms::TelegramReader reader;
    for (auto _ : state) {
        reader.feed(bytes);
        const auto r = reader.next();
        const drivers::lms::MeasuredValues m = drivers::lms::parse_measured_values(r->telegram);
        benchmark::DoNotOptimize(m.ranges.data());
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_Lms2xxReadLine)->Unit(benchmark::kMicrosecond);

// A real RoSi image from its lines: 190 lines of 361 values (a half turn and a bit, each value
// with its axis angle) through a calibrated mount into the 180 x 360 grid (rosi_assembly.hpp).
void BM_AssembleRosiImage(benchmark::State& state) {
    const RosiGeometry geometry;
    const LmsSweep sweep = LmsSweep::for_geometry(geometry);
    RosiMount mount;
    mount.offset_y_m = 0.015, mount.tilt_rad = 0.005;
    std::vector<RosiLine> lines(190);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        for (int j = 0; j < sweep.values; ++j) {
            lines[k].range_m.push_back(1.0f + 0.01f * static_cast<float>(j % 300));
            lines[k].axis_rad.push_back(0.3 + deg_to_rad(0.97) * (static_cast<double>(k) + j / 720.0));
        }
    }
    for (auto _ : state) benchmark::DoNotOptimize(assemble_rosi_image(lines, geometry, mount).range_m.data());
}
BENCHMARK(BM_AssembleRosiImage)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
