#pragma once
// A console reporter that also prints, once every benchmark ran, how many times longer each
// peer took than ours in the same run: the ratios docs/PERFORMANCE.md quotes (absolute times
// drift on shared machines, ratios of one run much less).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <iomanip>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace nbv::benchmarks {

/// Ours (a benchmark's full name, as printed) against every peer whose name starts with one of
/// the prefixes.
struct PeerComparison {
    std::string ours;
    std::vector<std::string> peer_prefixes;
};

class PeerRatioReporter : public benchmark::ConsoleReporter {
public:
    /// Colored only on a terminal (the library's own reporter follows --benchmark_color).
    explicit PeerRatioReporter(std::vector<PeerComparison> comparisons)
        : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular),
          comparisons_(std::move(comparisons)) {}

    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            if (r.error_occurred || r.run_type != Run::RT_Iteration || r.iterations == 0) continue;
            seconds_[r.benchmark_name()] = r.real_accumulated_time / static_cast<double>(r.iterations);
        }
    }

    void Finalize() override {
        ConsoleReporter::Finalize();
        std::ostream& out = GetOutputStream();
        for (const PeerComparison& c : comparisons_) {
            const auto ours = seconds_.find(c.ours);
            if (ours == seconds_.end() || !(ours->second > 0)) continue;
            for (const auto& [name, seconds] : seconds_) {
                for (const std::string& prefix : c.peer_prefixes) {
                    if (name.rfind(prefix, 0) != 0) continue;
                    out << "ratio " << name << " / " << c.ours << ": " << std::fixed
                        << std::setprecision(2) << seconds / ours->second << "x ("
                        << std::setprecision(1) << 1000 * seconds << " ms / "
                        << 1000 * ours->second << " ms)\n";
                }
            }
        }
    }

private:
    std::vector<PeerComparison> comparisons_;
    std::map<std::string, double> seconds_;  ///< real time per iteration, by benchmark name
};

/// BENCHMARK_MAIN with the ratios printed at the end.
inline int run_with_peer_ratios(int argc, char** argv, std::vector<PeerComparison> comparisons) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    PeerRatioReporter reporter(std::move(comparisons));
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    return 0;
}

}  // namespace nbv::benchmarks
