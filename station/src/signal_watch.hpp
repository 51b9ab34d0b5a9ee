#pragma once
// Ctrl-C (SIGINT) and SIGTERM for a program with threads: blocked in every thread (construct it
// before any other thread starts) and taken by one thread of its own, which calls the handler
// once. So a long run can stop cleanly and write what it has instead of dying mid-write.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace nbv::station {

class SignalWatch {
public:
    SignalWatch();
    ~SignalWatch();
    SignalWatch(const SignalWatch&) = delete;
    SignalWatch& operator=(const SignalWatch&) = delete;

    /// What to do on the signal (called on the watching thread; at once if it came already).
    void on_signal(std::function<void()> handler);
    bool fired() const { return fired_; }
    /// Blocks until a signal has come.
    void wait();

private:
    std::function<void()> handler_;
    std::atomic<bool> fired_{false}, done_{false};
    std::mutex mutex_;
    std::condition_variable cv_;
    std::thread thread_;
};

}  // namespace nbv::station
