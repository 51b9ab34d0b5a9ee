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

// station render's iso view: the walls cut at 1.9 m, the untextured triangles merged in 4 cm cubes,
// with or without the camera pictures as textures.
SessionSceneOptions iso_options(bool textures, double cluster_cell_m = default_view_options(true).cluster_cell_m) {
    SessionSceneOptions o = default_view_options(true);
    o.textures = textures, o.cluster_cell_m = cluster_cell_m;
    return o;
}

void BM_BuildSessionScene(benchmark::State& state, bool textures) {
    for (auto _ : state) benchmark::DoNotOptimize(session_scene(bench_session(), iso_options(textures)));
    state.counters["images"] = static_cast<double>(bench_session().images.size());
}
BENCHMARK_CAPTURE(BM_BuildSessionScene, VertexColors, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildSessionScene, Textured, true)->Unit(benchmark::kMillisecond);

void BM_RenderIsoFrame1280x720(benchmark::State& state, SessionSceneOptions options) {
    ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    const Scene scene = session_scene(bench_session(), options);
    OffscreenRenderer renderer(1280, 720);
    renderer.set_scene(scene);
    Camera camera = iso_camera(scene.bounds());
    for (auto _ : state) {
        camera.orbit(0.01, 0.0);  // a moving view, as when an operator drags
        benchmark::DoNotOptimize(renderer.render(camera));
    }
    std::size_t textured = 0;
    for (const TexturedMesh& m : scene.textured) textured += m.triangles();
    state.counters["triangles"] = static_cast<double>(scene.triangles());
    state.counters["textured"] = static_cast<double>(textured);
    state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.SetLabel(renderer.description());
}
BENCHMARK_CAPTURE(BM_RenderIsoFrame1280x720, Textured, iso_options(true))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderIsoFrame1280x720, VertexColors, iso_options(false))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderIsoFrame1280x720, UnmergedVertexColors, iso_options(false, 0.0))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace nbv::station

BENCHMARK_MAIN();
