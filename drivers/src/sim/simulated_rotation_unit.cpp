#include "nbv/drivers/sim/simulated_rotation_unit.hpp"

#include <unistd.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "nbv/drivers/lms/serial_port.hpp"  // serial_time_s
#include "pty.hpp"

namespace nbv::drivers {
namespace {
using clock = std::chrono::steady_clock;
double seconds(clock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

SimulatedRotationUnit::SimulatedRotationUnit(SimRotationUnitConfig config) : config_(config) {
    if (!(config_.turn_period_s > 0) || !(config_.report_period_s > 0) || config_.ticks_per_turn == 0 ||
        !(config_.baud > 0) || !(std::abs(config_.wobble) < 0.5)) {
        throw std::invalid_argument("simulated rotation unit: positive periods, ticks and baud, a wobble under 0.5");
    }
    pty_ = std::make_unique<Pty>(Pty::open("simulated rotation unit"));
    start_ = clock::now();
    thread_ = std::thread([this] { run(); });
}

SimulatedRotationUnit::~SimulatedRotationUnit() { unplug(); }

void SimulatedRotationUnit::unplug() {
    quit_.store(true);
    if (thread_.joinable()) thread_.join();
    pty_->close();
}

const std::string& SimulatedRotationUnit::line_path() const { return pty_->path; }

double SimulatedRotationUnit::true_angle_rad(clock::time_point t) const {
    // omega (t + w P / (2 pi) (1 - cos(2 pi t / P))): the speed omega (1 + w sin(2 pi t / P)).
    const double s = seconds(t - start_), omega = 2.0 * std::numbers::pi / config_.turn_period_s;
    const double p = config_.wobble_period_s;
    return omega * (s + config_.wobble * p / (2.0 * std::numbers::pi) * (1.0 - std::cos(2.0 * std::numbers::pi * s / p)));
}

std::uint32_t SimulatedRotationUnit::micros_at(clock::time_point t) const {
    const double us = seconds(t - start_) * (1.0 + config_.drift_ppm * 1e-6) * 1e6;
    return static_cast<std::uint32_t>(config_.start_micros + static_cast<std::uint64_t>(us));  // wraps at 2^32
}

void SimulatedRotationUnit::run() {
    const double turn = 2.0 * std::numbers::pi;
    double next_index_rad = turn;  // the index pulse at every full turn
    clock::time_point next = start_;
    while (!quit_.load()) {
        std::string report;
        const clock::time_point now = clock::now();
        const double angle = true_angle_rad(now);
        if (config_.kind == SimRotationUnitConfig::Kind::Encoder) {
            if (now >= next) {
                const double turns = angle / turn;
                const auto ticks = static_cast<std::uint32_t>((turns - std::floor(turns)) * config_.ticks_per_turn) %
                                   config_.ticks_per_turn;
                report = "A " + std::to_string(ticks) + " " + std::to_string(micros_at(now)) + "\n";
                next += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(config_.report_period_s));
            }
        } else if (angle >= next_index_rad) {
            // The pulse's own time (the unit stamps it in hardware), back from now at today's speed.
            const auto ms = std::chrono::milliseconds(1);
            const double speed = (angle - true_angle_rad(now - ms)) / 1e-3;
            const auto crossing = now - std::chrono::duration_cast<clock::duration>(
                                            std::chrono::duration<double>((angle - next_index_rad) / speed));
            report = "I " + std::to_string(micros_at(crossing)) + "\n";
            next_index_rad += turn;
        }
        if (!report.empty() && !silent_.load()) {
            // The report leaves at the unit's rate: it arrives after its bytes' time.
            std::this_thread::sleep_for(std::chrono::duration<double>(serial_time_s(report.size(), config_.baud)));
            if (::write(pty_->device, report.data(), report.size()) > 0) reports_.fetch_add(1);
        }
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
}

}  // namespace nbv::drivers
