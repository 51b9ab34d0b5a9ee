#include "signal_watch.hpp"

#include <signal.h>

#include <ctime>

namespace nbv::station {
namespace {
sigset_t watched_signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    return set;
}
}  // namespace

SignalWatch::SignalWatch() {
    const sigset_t set = watched_signals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);  // threads made from now on inherit it
    thread_ = std::thread([this, set] {
        const timespec every{0, 200'000'000};
        while (!done_) {
            if (sigtimedwait(&set, nullptr, &every) < 0) continue;
            std::function<void()> handler;
            {
                std::lock_guard lock(mutex_);
                fired_ = true;
                handler = handler_;
            }
            cv_.notify_all();
            if (handler) handler();
            break;
        }
    });
}

SignalWatch::~SignalWatch() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
    const sigset_t set = watched_signals();
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

void SignalWatch::on_signal(std::function<void()> handler) {
    {
        std::lock_guard lock(mutex_);
        handler_ = handler;
        if (!fired_) return;
    }
    if (handler) handler();
}

void SignalWatch::wait() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return fired_.load(); });
}

}  // namespace nbv::station
