#include "nbv/drivers/sim/simulated_line_base.hpp"

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <sstream>

#include "pty.hpp"

namespace nbv::drivers {

SimulatedLineBase::SimulatedLineBase(MobileBase& base, double odometry_period_s)
    : base_(base), odometry_period_s_(odometry_period_s), pty_(std::make_unique<Pty>(Pty::open("simulated base"))) {
    thread_ = std::thread([this] { run(); });
}

SimulatedLineBase::~SimulatedLineBase() { unplug(); }

const std::string& SimulatedLineBase::line_path() const { return pty_->path; }

void SimulatedLineBase::unplug() {
    quit_.store(true);
    if (thread_.joinable()) thread_.join();
    pty_->close();
}

void SimulatedLineBase::report_odometry() {
    const Pose2 p = base_.odometry();
    const auto micros = static_cast<unsigned long long>(base_.time_s() * 1e6);
    char text[128];
    const int n = std::snprintf(text, sizeof(text), "O %.6f %.6f %.6f %llu\n", p.x_m, p.y_m, p.yaw_rad, micros);
    (void)!::write(pty_->device, text, static_cast<std::size_t>(n));
}

void SimulatedLineBase::answer(const std::string& line) {
    std::istringstream in(line);
    char command = 0;
    double amount = 0.0;
    in >> command;
    if (command == 'S') {
        stops_.fetch_add(1);
        return;  // the simulated motions are over by the time a stop comes
    }
    if ((command != 'T' && command != 'R') || !(in >> amount)) {
        const std::string x = "X 0 not a motion: " + line + "\n";
        (void)!::write(pty_->device, x.data(), x.size());
        return;
    }
    if (ignore_.load()) return;
    const MotionResult r = command == 'T' ? base_.translate(amount) : base_.rotate(amount);
    char text[160];
    int n = 0;
    const double moved = command == 'T' ? r.moved_m : (r.completed ? amount : 0.0);
    if (r.completed) {
        n = std::snprintf(text, sizeof(text), "D %.6f\n", moved);
    } else if (r.blocked_after_m >= 0.0) {
        n = std::snprintf(text, sizeof(text), "B %.6f %.6f %.6f\n", moved, r.blocked_after_m, r.contact_bearing_rad);
    } else {
        n = std::snprintf(text, sizeof(text), "X %.6f %s\n", moved, r.reason.substr(0, 100).c_str());
    }
    report_odometry();
    (void)!::write(pty_->device, text, static_cast<std::size_t>(n));
}

void SimulatedLineBase::run() {
    std::string pending;
    char bytes[256];
    auto next_report = std::chrono::steady_clock::now();
    while (!quit_.load()) {
        pollfd p{pty_->device, POLLIN, 0};
        if (::poll(&p, 1, 10) > 0 && (p.revents & POLLIN)) {
            const ssize_t n = ::read(pty_->device, bytes, sizeof(bytes));
            if (n > 0) pending.append(bytes, static_cast<std::size_t>(n));
            for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
                answer(pending.substr(0, nl));
                pending.erase(0, nl + 1);
            }
        }
        if (std::chrono::steady_clock::now() >= next_report) {
            report_odometry();
            next_report += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                std::chrono::duration<double>(odometry_period_s_));
        }
    }
}

}  // namespace nbv::drivers
