#include "nbv/drivers/lms/rotation_unit.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace nbv::drivers {
namespace {

constexpr double kClockWrapS = 4294967296.0 * 1e-6;  // 2^32 microseconds

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

bool read_u32(std::string_view word, std::uint32_t& value) {
    const auto r = std::from_chars(word.data(), word.data() + word.size(), value);
    return r.ec == std::errc() && r.ptr == word.data() + word.size();
}

/// The unit's clock unwrapped: false where `micros` comes before the last report (not a wrap).
bool unwrap_clock(std::uint32_t micros, bool first, std::uint32_t& last_micros, double& wraps_s, double& t_s) {
    if (!first && micros < last_micros) {
        if (last_micros - micros < 0x80000000u) return false;  // earlier, not wrapped
        wraps_s += kClockWrapS;
    } else if (!first && micros == last_micros) {
        return false;
    }
    last_micros = micros;
    t_s = wraps_s + micros * 1e-6;
    return true;
}

/// Linear interpolation of y at x in the sorted xs; nullopt outside them.
std::optional<double> interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
    if (xs.empty() || x < xs.front() || x > xs.back()) return std::nullopt;
    const auto it = std::upper_bound(xs.begin(), xs.end(), x);
    if (it == xs.end()) return ys.back();
    const std::size_t k = static_cast<std::size_t>(it - xs.begin());  // xs[k-1] <= x < xs[k]
    const double f = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
    return ys[k - 1] + f * (ys[k] - ys[k - 1]);
}

}  // namespace

EncoderAngles::EncoderAngles(std::uint32_t ticks_per_turn) : ticks_per_turn_(ticks_per_turn) {
    if (ticks_per_turn == 0) throw std::invalid_argument("rotation unit: ticks_per_turn must be > 0");
}

bool EncoderAngles::take(std::string_view line, std::string& why) {
    const std::vector<std::string_view> w = words(line);
    std::uint32_t ticks = 0, micros = 0;
    if (w.size() != 3 || w[0] != "A" || !read_u32(w[1], ticks) || !read_u32(w[2], micros)) {
        why = "not an encoder report \"A <ticks> <micros>\": \"" + std::string(line.substr(0, 60)) + "\"";
        return false;
    }
    if (ticks >= ticks_per_turn_) {
        why = "encoder count " + std::to_string(ticks) + " beyond the turn's " + std::to_string(ticks_per_turn_);
        return false;
    }
    const bool first = t_s_.empty();
    std::uint32_t last_micros = last_micros_;
    double wraps = clock_wraps_s_, t = 0.0;
    if (!unwrap_clock(micros, first, last_micros, wraps, t)) {
        why = "encoder report at " + std::to_string(micros) + " us, not after the last (" + std::to_string(last_micros_) + " us)";
        return false;
    }
    if (!first) {
        // The unit turns less than half a turn between reports: the shorter way round.
        const double n = ticks_per_turn_;
        double delta = static_cast<double>(ticks) - static_cast<double>(last_ticks_);
        if (delta > n / 2) delta -= n;
        if (delta <= -n / 2) delta += n;
        turns_ += delta / n;
    } else {
        // A count of n means the angle lies in [n, n + 1) ticks: its middle.
        turns_ = (static_cast<double>(ticks) + 0.5) / ticks_per_turn_;
    }
    last_ticks_ = ticks;
    last_micros_ = last_micros;
    clock_wraps_s_ = wraps;
    t_s_.push_back(t);
    angle_rad_.push_back(2.0 * M_PI * turns_);
    return true;
}

std::optional<double> EncoderAngles::angle_rad(double t_s) const { return interpolate(t_s_, angle_rad_, t_s); }

std::optional<double> EncoderAngles::last_time_s() const {
    return t_s_.empty() ? std::nullopt : std::optional<double>(t_s_.back());
}

bool IndexedAngles::take(std::string_view line, std::string& why) {
    const std::vector<std::string_view> w = words(line);
    std::uint32_t micros = 0;
    if (w.size() != 2 || w[0] != "I" || !read_u32(w[1], micros)) {
        why = "not an index pulse \"I <micros>\": \"" + std::string(line.substr(0, 60)) + "\"";
        return false;
    }
    std::uint32_t last_micros = last_micros_;
    double wraps = clock_wraps_s_, t = 0.0;
    if (!unwrap_clock(micros, t_s_.empty(), last_micros, wraps, t)) {
        why = "index pulse at " + std::to_string(micros) + " us, not after the last (" + std::to_string(last_micros_) + " us)";
        return false;
    }
    last_micros_ = last_micros;
    clock_wraps_s_ = wraps;
    t_s_.push_back(t);
    return true;
}

std::optional<double> IndexedAngles::angle_rad(double t_s) const {
    if (t_s_.size() < 2 || t_s < t_s_.front() || t_s > t_s_.back()) return std::nullopt;
    // A full turn between pulses k-1 and k, at the speed of that turn.
    const auto it = std::upper_bound(t_s_.begin(), t_s_.end(), t_s);
    const std::size_t k = it == t_s_.end() ? t_s_.size() - 1 : static_cast<std::size_t>(it - t_s_.begin());
    const double f = (t_s - t_s_[k - 1]) / (t_s_[k] - t_s_[k - 1]);
    return 2.0 * M_PI * (static_cast<double>(k - 1) + f);
}

std::optional<double> IndexedAngles::last_time_s() const {
    return t_s_.empty() ? std::nullopt : std::optional<double>(t_s_.back());
}

}  // namespace nbv::drivers
