// The web station's costs: how much viewers streaming the live 3D view slow an exploration (an
// auto-approved supervised exploration to Finished, with 0 or 10 MJPEG viewers of one view, or
// of ten different views; the two-room test world, or the built-in building with
// NBV_BENCH_WORLD=builtin), and the time from an operator's approval (POST /api/approve on
// loopback) to the start of the robot's move; and what the front door adds to a request (GET
// /api/state on a new connection, through the door or straight to the server behind it).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>

#include "nbv/drivers/world/world_loader.hpp"

#include "live_station.hpp"

namespace nbv::testing {
namespace {

using namespace std::chrono_literals;

struct Viewer {
    std::atomic<int> frames{0};
    std::atomic<bool> first{false};
    std::thread thread;
};

void BM_ExplorationWithViewers(benchmark::State& state) {
    const int viewers = static_cast<int>(state.range(0));
    const bool distinct = state.range(1) != 0;
    double frames = 0, seconds = 0, scans = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const char* which = std::getenv("NBV_BENCH_WORLD");
        const bool builtin = which && std::string(which) == "builtin";
        LiveStation station(/*auto_approve=*/true, /*max_scans=*/builtin ? 60 : 30, /*start_now=*/false,
                            builtin ? drivers::load_world(builtin_world()) : two_rooms_with_door(),
                            builtin ? Pose2{4.6, 4.0, 0.0} : Pose2{2.0, 2.0, 0.0});
        std::atomic<bool> done{false};
        std::vector<std::unique_ptr<Viewer>> watching;
        for (int v = 0; v < viewers; ++v) {
            auto viewer = std::make_unique<Viewer>();
            Viewer* w = viewer.get();
            const std::string path = "/stream.mjpg?w=960&h=540&yaw=" + std::to_string(distinct ? 20 * v : 0);
            const int port = station.server().port();
            w->thread = std::thread([w, path, port, &done] {
                httplib::Client client("127.0.0.1", port);
                client.set_read_timeout(std::chrono::seconds(60));
                std::string buffer;
                client.Get(path.c_str(), [&](const char* data, std::size_t n) {
                    buffer.append(data, n);
                    for (std::size_t at; (at = buffer.find("--nbvframe", 1)) != std::string::npos;) {
                        buffer.erase(0, at);
                        ++w->frames;
                        w->first = true;
                    }
                    return !done.load();
                });
            });
            watching.push_back(std::move(viewer));
        }
        // Every viewer has its first frame before the mission starts.
        for (const auto& w : watching) {
            while (!w->first) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        state.ResumeTiming();
        const auto begin = std::chrono::steady_clock::now();
        station.start();
        station.join();
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        state.PauseTiming();
        seconds += s;
        done = true;
        station.server().stop();
        for (auto& w : watching) {
            w->thread.join();
            frames += w->frames;
        }
        scans += station.loop().state().value("scans", 0);
        if (station.loop().state().value("scans", 0) < 3) state.SkipWithError("the exploration took fewer than 3 images");
        state.ResumeTiming();
    }
    state.counters["frames_per_viewer"] = viewers ? frames / viewers / state.iterations() : 0.0;
    state.counters["exploration_s"] = seconds / state.iterations();
    state.counters["images"] = scans / state.iterations();
}
BENCHMARK(BM_ExplorationWithViewers)
    ->ArgNames({"viewers", "distinct"})
    ->Args({0, 0})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Iterations(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

void BM_ApprovalToMove(benchmark::State& state) {
    std::unique_ptr<LiveStation> station;
    std::unique_ptr<ApiClient> api;
    for (auto _ : state) {
        if (!station || api->state()["phase"] == "ended") {
            station = std::make_unique<LiveStation>();
            api = std::make_unique<ApiClient>(station->server().port(), station->token());
        }
        if (!api->wait_for_pending()) {
            state.SkipWithError("no proposal");
            break;
        }
        const auto before = station->loop().last_move_started();
        const auto sent = std::chrono::steady_clock::now();
        if (api->post("/api/approve").status != 200) {
            state.SkipWithError("approval refused");
            break;
        }
        const auto moved = station->loop().last_move_started();
        if (moved == before) {
            state.SkipWithError("the move did not start");
            break;
        }
        state.SetIterationTime(std::chrono::duration<double>(moved - sent).count());
    }
}
BENCHMARK(BM_ApprovalToMove)->Iterations(12)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_StateRequest(benchmark::State& state) {
    const bool through_door = state.range(0) != 0;
    LiveStation station;
    ApiClient api(station.server().port(), station.token());
    if (!api.wait_for_pending()) return state.SkipWithError("no proposal");
    const int port = through_door ? station.server().port() : station.server().server_port();
    for (auto _ : state) {
        httplib::Client client("127.0.0.1", port);  // a new connection each time, as the door makes them
        const auto r = client.Get("/api/state");
        if (!r || r->status != 200) return state.SkipWithError("no state");
        benchmark::DoNotOptimize(r->body.size());
    }
    state.SetLabel(through_door ? "through the front door" : "straight to the server");
}
BENCHMARK(BM_StateRequest)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace nbv::testing

// As `station explore --web` does before it starts any thread.
int main(int argc, char** argv) {
    nbv::station::use_one_renderer_thread();
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
