#pragma once
// Data parallelism for the engine's hot loops, with results that do not depend on the number of
// threads: the work is cut into a fixed number of chunks, whatever runs them, and callers reduce
// the chunks' results in chunk order.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace nbv {

/// Threads to use for `requested` (0: all cores).
inline int thread_count(int requested) {
    if (requested > 0) return requested;
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// Calls fn(chunk, begin, end) for `chunks` consecutive ranges covering [0, n), on up to
/// `threads` threads (0: all cores). Returns when all are done.
template <typename Fn>
void parallel_chunks(std::size_t n, int chunks, int threads, Fn&& fn) {
    chunks = std::max(1, chunks);
    const auto range = [&](int c) {
        return std::pair<std::size_t, std::size_t>(n * c / chunks, n * (c + 1) / chunks);
    };
    const int workers = std::min(thread_count(threads), chunks);
    if (workers <= 1 || n < static_cast<std::size_t>(chunks)) {
        for (int c = 0; c < chunks; ++c) fn(c, range(c).first, range(c).second);
        return;
    }
    std::atomic<int> next{0};
    const auto work = [&] {
        for (int c; (c = next.fetch_add(1)) < chunks;) fn(c, range(c).first, range(c).second);
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
}

}  // namespace nbv
