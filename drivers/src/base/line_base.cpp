#include "nbv/drivers/base/line_base.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace nbv::drivers {
namespace {

using clock = std::chrono::steady_clock;

std::vector<std::string> words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

bool number(const std::string& word, double& value) {
    const auto r = std::from_chars(word.data(), word.data() + word.size(), value);
    return r.ec == std::errc() && r.ptr == word.data() + word.size() && std::isfinite(value);
}

LineBaseConfig checked(LineBaseConfig c) {
    if (!(c.max_speed_mps > 0) || !(c.max_turn_rate_rad_s > 0) || !(c.answer_margin_s > 0)) {
        throw std::invalid_argument("serial base: max_speed_mps, max_turn_rate_rad_s and answer_margin_s must be > 0");
    }
    return c;
}

}  // namespace

LineBase::LineBase(LineBaseConfig config)
    : config_(checked(std::move(config))), port_(config_.port, config_.baud), epoch_(clock::now()) {
    thread_ = std::thread([this] { read(); });
}

LineBase::~LineBase() {
    quit_.store(true);
    if (thread_.joinable()) thread_.join();
}

double LineBase::time_s() const { return std::chrono::duration<double>(clock::now() - epoch_).count(); }

int LineBase::lines_refused() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return refused_;
}

bool LineBase::take(const std::string& line) {
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0].size() != 1) return false;
    std::vector<double> v(w.size() - 1);
    const char kind = w[0][0];
    const std::size_t numbers = kind == 'X' ? std::min<std::size_t>(1, v.size()) : v.size();
    for (std::size_t i = 0; i < numbers; ++i) {
        if (!number(w[i + 1], v[i])) return false;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    if (kind == 'O' && w.size() == 5) {
        last_odometry_ = Pose2{v[0], v[1], v[2]};
        last_clock_s_ = v[3] * 1e-6;
        if (!first_odometry_) first_odometry_ = last_odometry_;
        return true;
    }
    if (kind == 'D' && w.size() == 2) return replies_.push_back({'D', v[0]}), true;
    if (kind == 'B' && w.size() == 4) return replies_.push_back({'B', v[0], v[1], v[2]}), true;
    if (kind == 'X' && w.size() >= 2) {
        std::string rest;
        for (std::size_t i = 2; i < w.size(); ++i) rest += (rest.empty() ? "" : " ") + w[i];
        return replies_.push_back({'X', v[0], -1.0, 0.0, rest.empty() ? "the base refused" : rest}), true;
    }
    return false;
}

void LineBase::read() {
    std::string pending;
    std::vector<std::uint8_t> bytes;
    while (!quit_.load()) {
        bytes.clear();
        const DeviceStatus s = port_.read_some(bytes, 0.05);
        if (s == DeviceStatus::DeviceLost) return lost_.store(true);
        if (s != DeviceStatus::Ok) continue;
        pending.append(bytes.begin(), bytes.end());
        for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
            const std::string line = pending.substr(0, nl);
            pending.erase(0, nl + 1);
            if (!take(line)) {
                const std::lock_guard<std::mutex> lock(mutex_);
                ++refused_;
            }
        }
        if (pending.size() > 512) pending.clear();
    }
}

MotionResult LineBase::move(char command, double amount, double expected_s) {
    MotionResult out;
    const auto fail = [&](DeviceStatus status, const std::string& why) {
        out.status = status, out.reason = why, out.duration_s = 0.0;
        return out;
    };
    if (interrupted_.load()) return fail(DeviceStatus::Interrupted, "interrupted before the motion");
    if (lost_.load()) return fail(DeviceStatus::DeviceLost, "the base's line (" + config_.port + ") is gone");
    // The odometry's origin first: a base that reports none cannot be followed.
    for (const double until = time_s() + config_.answer_margin_s;;) {
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            if (first_odometry_) {
                replies_.clear();
                break;
            }
        }
        if (lost_.load()) return fail(DeviceStatus::DeviceLost, "the base's line (" + config_.port + ") is gone");
        if (time_s() > until) return fail(DeviceStatus::Timeout, "the base reports no odometry (\"O ...\" lines)");
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    char text[64];
    std::snprintf(text, sizeof(text), "%c %.6f\n", command, amount);
    const std::string request = text;
    const double began = time_s();
    if (port_.write({reinterpret_cast<const std::uint8_t*>(request.data()), request.size()}, 1.0) != DeviceStatus::Ok) {
        return fail(lost_.load() ? DeviceStatus::DeviceLost : DeviceStatus::Timeout, "the base took no command");
    }
    const double deadline = began + expected_s + config_.answer_margin_s;
    double stop_deadline = 0.0;  // once stopped: how long the base's answer to it is waited for
    std::optional<Reply> reply;
    while (!reply) {
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            if (!replies_.empty()) reply = replies_.front(), replies_.pop_front();
        }
        if (reply) break;
        if (lost_.load()) return fail(DeviceStatus::DeviceLost, "the base's line (" + config_.port + ") is gone");
        const bool late = time_s() > deadline;
        if ((interrupted_.load() || late) && stop_deadline == 0.0) {
            static const std::uint8_t stop[] = {'S', '\n'};
            port_.write(stop, 0.5);
            stop_deadline = time_s() + 1.0;
            out.status = late ? DeviceStatus::Timeout : DeviceStatus::Interrupted;
            out.reason = late ? "the base did not finish within " + std::to_string(expected_s + config_.answer_margin_s) +
                                    " s: stopped"
                              : "interrupted: stopped";
        }
        if (stop_deadline > 0.0 && time_s() > stop_deadline) break;  // no answer to the stop either
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    out.duration_s = time_s() - began;
    if (reply && command == 'T') out.moved_m = reply->moved;
    if (stop_deadline > 0.0 || !reply) return out;  // stopped: how far it got, where the base said
    if (reply->kind == 'D') {
        out.completed = true;
    } else if (reply->kind == 'B') {
        out.blocked_after_m = reply->after_m, out.contact_bearing_rad = reply->bearing_rad;
        out.reason = "a contact stopped the base";
    } else {
        out.reason = "the base: " + reply->words;
    }
    return out;
}

MotionResult LineBase::rotate(double angle_rad) {
    return move('R', angle_rad, std::abs(angle_rad) / config_.max_turn_rate_rad_s);
}

MotionResult LineBase::translate(double distance_m) {
    return move('T', distance_m, std::abs(distance_m) / config_.max_speed_mps);
}

Pose2 LineBase::odometry() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!first_odometry_) return config_.start;
    // The base's own odometry from its first report, placed at the start pose.
    const Pose2 delta = first_odometry_->inverse() * *last_odometry_;
    return config_.start * delta;
}

std::optional<BaseReading> LineBase::reading() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!last_odometry_) return std::nullopt;
    return BaseReading{*last_odometry_, last_clock_s_};
}

}  // namespace nbv::drivers
