// Rendering speed: frames of a session's whole model at 1280x720 off-screen (llvmpipe here),
// and building its scene. The session: $NBV_BENCH_SESSION, else the small fixed test session.
// For the built-in building's whole model:
//     build/station/station explore --out out/session
//     NBV_BENCH_SESSION=out/session build/tests/benchmarks/render_benchmarks
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "render/gl_renderer.hpp"
#include "render/session_scene.hpp"

namespace nbv::station {
namespace {

const SessionContents& bench_session() {
    static const SessionContents s = [] {
        const char* dir = std::getenv("NBV_BENCH_SESSION");
        return load_session_contents(dir ? dir : NBV_TEST_SESSION_DIR);
    }();
    return s;
}

SessionSceneOptions iso_options() { return default_view_options(true); }  // station render's

void BM_BuildSessionScene(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(session_scene(bench_session(), iso_options()));
    state.counters["images"] = static_cast<double>(bench_session().images.size());
}
BENCHMARK(BM_BuildSessionScene)->Unit(benchmark::kMillisecond);

void BM_RenderIsoFrameUnmerged1280x720(benchmark::State& state) {
    ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    SessionSceneOptions o = iso_options();
    o.cluster_cell_m = 0.0;
    const Scene scene = session_scene(bench_session(), o);
    OffscreenRenderer renderer(1280, 720);
    renderer.set_scene(scene);
    Camera camera = iso_camera(scene.bounds());
    for (auto _ : state) {
        camera.orbit(0.01, 0.0);
        benchmark::DoNotOptimize(renderer.render(camera));
    }
    state.counters["triangles"] = static_cast<double>(scene.triangles());
    state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderIsoFrameUnmerged1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderIsoFrame1280x720(benchmark::State& state) {
    ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    const Scene scene = session_scene(bench_session(), iso_options());
    OffscreenRenderer renderer(1280, 720);
    renderer.set_scene(scene);
    Camera camera = iso_camera(scene.bounds());
    for (auto _ : state) {
        camera.orbit(0.01, 0.0);  // a moving view, as when an operator drags
        benchmark::DoNotOptimize(renderer.render(camera));
    }
    state.counters["triangles"] = static_cast<double>(scene.triangles());
    state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.SetLabel(renderer.description());
}
BENCHMARK(BM_RenderIsoFrame1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace nbv::station

BENCHMARK_MAIN();
