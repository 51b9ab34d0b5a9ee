#pragma once
// A small seeded random generator (xoshiro256**, seeded by SplitMix64) with its own uniform and
// normal draws, so that the same seed gives the same numbers with any standard library.
#include <array>
#include <cstdint>

namespace nbv {

class Rng {
public:
    explicit Rng(std::uint64_t seed);
    /// A generator for stream `stream` of `seed`: independent streams for parallel work.
    Rng(std::uint64_t seed, std::uint64_t stream);

    std::uint64_t next_u64();
    /// Uniform in [0, 1).
    double uniform();
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Standard normal by the Box-Muller transform.
    double normal();
    double normal(double mean, double sigma) { return mean + sigma * normal(); }

private:
    std::array<std::uint64_t, 4> s_{};
    double spare_normal_ = 0.0;
    bool has_spare_ = false;
};

}  // namespace nbv
