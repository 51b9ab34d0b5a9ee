#include "nbv/drivers/lms/rosi_scanner.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "nbv/engine/math/minimum_delay_fit.hpp"

namespace nbv::drivers {
namespace {

using clock = std::chrono::steady_clock;

RosiGeometry geometry_of(const RosiScannerConfig& c) {
    RosiGeometry g;
    g.alpha_step_rad = c.lms.resolution_cdeg / 100.0 * kPi / 180.0;
    g.cone_rad = c.lms.angle_deg * kPi / 180.0;
    g.beta_step_rad = c.beta_step_rad;
    g.beta_span_rad = kPi;
    g.max_range_m = 8.0;  // the LMS200's 8 m mode (millimetres)
    return g;
}

RosiScannerConfig checked(RosiScannerConfig c) {
    const auto bad = [](const std::string& what) { throw std::invalid_argument("RoSi scanner: " + what); };
    if (!(c.beta_step_rad > 0) || c.beta_step_rad > kPi / 8) bad("beta_step_rad must be in (0, pi/8]");
    const double rows = kPi / c.beta_step_rad;
    if (std::abs(rows - std::round(rows)) > 0.01) bad("beta_step_rad must divide a half turn");
    if (!(c.mirror_hz > 0)) bad("mirror_hz must be > 0");
    if (!(c.line_latency_s >= 0) || c.line_latency_s > 1) bad("line_latency_s must be in [0, 1] s");
    if (!(c.image_timeout_s > 0)) bad("image_timeout_s must be > 0");
    if (!(c.clock_window_s >= 1)) bad("clock_window_s must be >= 1 s");
    if (!SerialPort::supported_baud(c.unit.baud)) bad("the rotation unit's baud " + std::to_string(c.unit.baud));
    if (c.unit.kind == RotationUnitConfig::Kind::Encoder && c.unit.ticks_per_turn < 4) bad("ticks_per_turn must be >= 4");
    return c;
}

/// The mirror's passes a line's values come from (the LMS interlaces 0.5 and 0.25 deg lines).
int passes(const Lms200Config& c) { return std::max(1, static_cast<int>(std::lround(100.0 / c.resolution_cdeg))); }

}  // namespace

RosiScanner::RosiScanner(RosiScannerConfig config)
    : config_(checked(std::move(config))),
      geometry_(geometry_of(config_)),
      sweep_(LmsSweep::for_geometry(geometry_)),
      lms_(config_.lms),
      epoch_(clock::now()) {
    unit_port_ = std::make_unique<SerialPort>(config_.unit.port, config_.unit.baud);
    if (config_.unit.kind == RotationUnitConfig::Kind::Encoder) {
        angles_ = std::make_unique<EncoderAngles>(config_.unit.ticks_per_turn);
    } else {
        angles_ = std::make_unique<IndexedAngles>();
    }
    unit_thread_ = std::thread([this] { read_unit(); });
}

RosiScanner::~RosiScanner() {
    quit_.store(true);
    if (unit_thread_.joinable()) unit_thread_.join();
}

double RosiScanner::host_now() const { return std::chrono::duration<double>(clock::now() - epoch_).count(); }

void RosiScanner::read_unit() {
    std::string pending;
    std::vector<std::uint8_t> bytes;
    while (!quit_.load()) {
        bytes.clear();
        const DeviceStatus s = unit_port_->read_some(bytes, 0.05);
        const double arrived = host_now();
        if (s == DeviceStatus::DeviceLost) {
            unit_lost_.store(true);
            return;
        }
        if (s != DeviceStatus::Ok) continue;
        pending.append(bytes.begin(), bytes.end());
        const std::lock_guard<std::mutex> lock(unit_mutex_);
        for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
            const std::string line = pending.substr(0, nl);
            pending.erase(0, nl + 1);
            std::string why;
            if (!angles_->take(line, why)) {
                ++reports_refused_, last_refusal_ = why;
                continue;
            }
            // Its last byte came at `arrived` at the latest: the report was made its bytes' time before.
            const double host = arrived - serial_time_s(line.size() + 1, config_.unit.baud);
            unit_clock_.emplace_back(*angles_->last_time_s(), host);
            while (unit_clock_.front().second < host - config_.clock_window_s) unit_clock_.pop_front();
        }
        if (pending.size() > 256) ++reports_refused_, last_refusal_ = "256 bytes without a line's end", pending.clear();
    }
}

bool RosiScanner::fit_times(const std::vector<Arrival>& arrivals, LineTimes& fit) const {
    if (arrivals.empty()) return false;
    // The lines' count: one after the other, unless the reader dropped a telegram between two
    // (a bad checksum): then as many as the time between them holds. Not by time alone: a read
    // that came late would count a line too many.
    const double period = passes(config_.lms) / config_.mirror_hz;
    fit.k.resize(arrivals.size());
    std::vector<double> at(arrivals.size());
    for (std::size_t i = 0; i < arrivals.size(); ++i) {
        at[i] = arrivals[i].host_s;
        if (i == 0) continue;
        const bool lost = arrivals[i].dropped != arrivals[i - 1].dropped;
        fit.k[i] = fit.k[i - 1] + (lost ? std::max(1.0, std::round((at[i] - at[i - 1]) / period)) : 1.0);
    }
    fit.line_time = LinearMap{at[0], period};
    if (arrivals.size() >= 2) fit.line_time = fit_minimum_delay(fit.k, at).value_or(fit.line_time);
    fit.delay_max_s = 0.0;
    for (std::size_t i = 0; i < arrivals.size(); ++i) fit.delay_max_s = std::max(fit.delay_max_s, at[i] - fit.line_time(fit.k[i]));
    const std::lock_guard<std::mutex> lock(unit_mutex_);
    if (unit_clock_.size() < 2) return false;
    std::vector<double> unit_s, host_s;
    for (const auto& [u, h] : unit_clock_) unit_s.push_back(u), host_s.push_back(h);
    if (unit_s.size() < 8) {
        // A few reports (a unit with an index reports once a turn): their drift would be the
        // delays' noise; the clocks run at the same rate (within 100 ppm), offset by the least delay.
        double offset = host_s[0] - unit_s[0];
        for (std::size_t k = 1; k < unit_s.size(); ++k) offset = std::min(offset, host_s[k] - unit_s[k]);
        fit.host_of_unit = LinearMap{offset, 1.0};
    } else {
        const std::optional<LinearMap> host_of_unit = fit_minimum_delay(unit_s, host_s);
        if (!host_of_unit) return false;
        fit.host_of_unit = *host_of_unit;
    }
    fit.last_report_s = *angles_->last_time_s();
    return true;
}

double RosiScanner::sweep_end_s(double last_byte_s, std::size_t bytes) const {
    // Its telegram's own size: a line with remission is half as long again on the line.
    return last_byte_s - serial_time_s(bytes, lms_.baud()) - config_.line_latency_s;
}

std::optional<double> RosiScanner::value_angle(const LineTimes& fit, const std::vector<Arrival>& arrivals, std::size_t i,
                                               std::size_t j, bool& not_yet) const {
    const int n_passes = passes(config_.lms);
    const double turn_s = 1.0 / config_.mirror_hz, span = sweep_.step_rad * (sweep_.values - 1);
    const double end = sweep_end_s(fit.line_time(fit.k[i]), arrivals[i].line.bytes);
    // Value j: in pass j mod passes, at its angle's share of the mirror's sweep.
    const double t = end - (n_passes - 1 - static_cast<int>(j % n_passes)) * turn_s -
                     (span - static_cast<double>(j) * sweep_.step_rad) / (2.0 * kPi) * turn_s;
    const double u = fit.host_of_unit.inverse(t);
    not_yet = u > fit.last_report_s;  // the unit has not reported past it yet
    if (not_yet) return std::nullopt;
    const std::lock_guard<std::mutex> lock(unit_mutex_);
    return angles_->angle_rad(u);  // nullopt: before the unit's first report
}

std::vector<RosiLine> RosiScanner::lines_from(const std::vector<Arrival>& arrivals, const LineTimes& fit,
                                               double fallback_rad) const {
    std::vector<RosiLine> lines(arrivals.size());
    bool not_yet = false;
    for (std::size_t i = 0; i < arrivals.size(); ++i) {
        const std::vector<std::optional<double>>& ranges = arrivals[i].line.ranges_m;
        lines[i].range_m.resize(ranges.size());
        lines[i].axis_rad.resize(ranges.size());
        for (std::size_t j = 0; j < ranges.size(); ++j) {
            lines[i].axis_rad[j] = value_angle(fit, arrivals, i, j, not_yet).value_or(fallback_rad);
            lines[i].range_m[j] = ranges[j] ? static_cast<float>(*ranges[j]) : std::numeric_limits<float>::quiet_NaN();
        }
        // The unit's remission where it has it (0 for values outside its range).
        for (const float r : arrivals[i].line.remission) lines[i].remission.push_back(std::isnan(r) ? 0.0f : r);
    }
    return lines;
}

DeviceStatus RosiScanner::collect_lines(double turn_rad, std::vector<RosiLine>& lines, std::string& why) {
    lines.clear();
    if (interrupted_.load()) return why = "interrupted before the image began", DeviceStatus::Interrupted;
    if (!started_) {
        const LmsAnswer a = lms_.start();
        if (!a.ok()) return why = "the LMS200: " + a.why, a.status == DeviceStatus::Ok ? DeviceStatus::Timeout : a.status;
        started_ = true;
    }
    lms_.discard_pending();  // lines from before the request
    // ... and those on their way, or whose sweep began before it (the robot may still have
    // been moving): a line's first value was measured its passes' time before its last byte.
    const double requested = host_now(), sweep_s = passes(config_.lms) / config_.mirror_hz;
    const clock::time_point deadline =
        clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(config_.image_timeout_s));
    std::vector<Arrival> arrivals;
    LineTimes fit;
    while (true) {
        if (interrupted_.load()) return why = "interrupted during the image: discarded", DeviceStatus::Interrupted;
        if (unit_lost_.load()) return why = "the rotation unit's line (" + config_.unit.port + ") is gone", DeviceStatus::DeviceLost;
        if (clock::now() > deadline) {
            std::ostringstream w;
            const std::lock_guard<std::mutex> lock(unit_mutex_);
            w << "no turn of " << turn_rad * 180 / kPi << " deg within " << config_.image_timeout_s << " s (" << arrivals.size()
              << " lines from the LMS200, " << unit_clock_.size() << " reports from the rotation unit in the last "
              << config_.clock_window_s << " s" << (reports_refused_ ? ", the last refused: " + last_refusal_ : "") << ")";
            return why = w.str(), DeviceStatus::Timeout;
        }
        ScanLine line;
        const DeviceStatus s = lms_.next_line(line, 0.1);
        if (s == DeviceStatus::DeviceLost) return why = "the LMS200's line (" + config_.lms.port + ") is gone", s;
        if (s != DeviceStatus::Ok) continue;
        const double host = std::chrono::duration<double>(line.received - epoch_).count();
        if (sweep_end_s(host, line.bytes) - sweep_s < requested) continue;
        arrivals.push_back({std::move(line), host, lms_.dropped().bad_checksums + lms_.dropped().bad_lengths});
        if (!fit_times(arrivals, fit)) continue;
        const std::size_t mid = static_cast<std::size_t>(sweep_.values / 2);
        bool not_yet = false;
        const std::optional<double> first = value_angle(fit, arrivals, 0, mid, not_yet);
        if (!first) {
            // A line from before the unit's first report has no angle: dropped.
            if (!not_yet) arrivals.erase(arrivals.begin());
            continue;
        }
        // The turn so far, to the latest line the unit has reported past (a unit with an index
        // reports once a turn: the lines after its last pulse wait for the next one).
        std::size_t done = arrivals.size();
        while (done > 1) {
            bool after_report = false;
            value_angle(fit, arrivals, done - 1, sweep_.values - 1, after_report);
            if (!after_report) break;
            --done;
        }
        const std::optional<double> newest = value_angle(fit, arrivals, done - 1, mid, not_yet);
        if (!newest || std::abs(*newest - *first) < turn_rad) continue;
        arrivals.resize(done);
        lines = lines_from(arrivals, fit, *first);
        timing_.lines = static_cast<int>(done);
        timing_.latency_s = host_now() - arrivals.back().host_s;
        timing_.line_period_s = fit.line_time.slope;
        timing_.line_delay_max_s = fit.delay_max_s;
        timing_.clock_drift_ppm = (1.0 / fit.host_of_unit.slope - 1.0) * 1e6;
        return DeviceStatus::Ok;
    }
}

Acquisition RosiScanner::acquire() {
    Acquisition out;
    const double began = host_now();
    std::vector<RosiLine> lines;
    out.status = collect_lines(kPi + geometry_.beta_step_rad, lines, out.detail);
    if (!out.ok()) return out;
    const double lines_done = host_now();
    RosiAssemblyReport report;
    out.image = assemble_rosi_image(lines, geometry_, config_.mount, &report);
    out.image.stamp_s = host_now();
    timing_.latency_s += out.image.stamp_s - lines_done;  // the assembly's time after the lines'
    timing_.duration_s = out.image.stamp_s - began;
    timing_.rows_missing = report.rows_missing;
    const std::lock_guard<std::mutex> lock(unit_mutex_);
    timing_.reports_refused = reports_refused_;
    return out;
}

}  // namespace nbv::drivers
