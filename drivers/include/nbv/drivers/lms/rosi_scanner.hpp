#pragma once
// The real RoSi (paper, section II.A) behind the engine's DepthScanner: an LMS200 streaming scan
// lines (lms200.hpp) while a rotation unit turns it and reports its angle on its own line
// (rotation_unit.hpp). Each line is stamped on arrival; the lines' times come from a minimum-delay
// fit of their arrivals against their count (the mirror turns at a steady 75 Hz; a late read
// does not move them; a telegram dropped for its checksum leaves its gap), less the bytes' time on the line; the host's clock is mapped to the
// unit's by the same fit over the unit's reports; each value's time (the LMS's interlaced
// passes) gives its axis angle by the unit's interpolation; assemble_rosi_image makes the image
// with the mount (rosi_assembly.hpp). An image takes a half turn and a row from whatever angle
// the unit is at. Faults are data: a silent or lost LMS200 or rotation unit ends the image as
// Timeout or DeviceLost with the words; interrupt() ends it within 0.1 s.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "nbv/drivers/lms/lms200.hpp"
#include "nbv/drivers/lms/rotation_unit.hpp"
#include "nbv/engine/acquisition/rosi_assembly.hpp"
#include "nbv/engine/math/minimum_delay_fit.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

struct RotationUnitConfig {
    std::string port;                   ///< its serial line (/dev/ttyUSB1)
    int baud = 115200;
    enum class Kind { Encoder, Index } kind = Kind::Encoder;  ///< "A <ticks> <micros>" or "I <micros>"
    std::uint32_t ticks_per_turn = 4096;  ///< an encoder's count per turn
};

struct RosiScannerConfig {
    Lms200Config lms;                      ///< the variant sets the image's columns (cone, alpha step)
    RotationUnitConfig unit;
    double beta_step_rad = 0.017453292519943295;  ///< the image's rows: one per degree of turn
    RosiMount mount;                       ///< from a calibration (calibrate_rosi_mount)
    double mirror_hz = 75.0;               ///< the LMS200's mirror: a 0.5 deg line takes 2 turns, 0.25 deg 4
    double line_latency_s = 0.0;           ///< from a line's last value to its first byte on the line
    double image_timeout_s = 30.0;         ///< the longest an image may take
    double clock_window_s = 30.0;          ///< the unit's reports the clock mapping uses (the latest)
};

/// How the last image went (figures for docs/ACQUISITION.md and the log).
struct RosiTiming {
    double latency_s = 0.0;        ///< from the last line's arrival to the assembled image
    double duration_s = 0.0;       ///< the whole image, from the request
    double line_period_s = 0.0;    ///< the lines' fitted period
    double line_delay_max_s = 0.0; ///< the latest arrival beyond the fit (the reads' jitter)
    double clock_drift_ppm = 0.0;  ///< the unit's clock against the host's
    int lines = 0;                 ///< lines the image was made from
    int rows_missing = 0;
    int reports_refused = 0;       ///< unit lines that were not reports (so far)
};

class RosiScanner final : public DepthScanner {
public:
    /// Opens both lines (SerialError naming a path that cannot be opened) after checking the
    /// configuration (std::invalid_argument naming what is wrong).
    explicit RosiScanner(RosiScannerConfig config);
    ~RosiScanner() override;
    RosiScanner(const RosiScanner&) = delete;
    RosiScanner& operator=(const RosiScanner&) = delete;

    const RosiGeometry& geometry() const override { return geometry_; }
    Acquisition acquire() override;
    void interrupt() override { interrupted_.store(true); }

    /// The lines of a turn of at least `turn_rad` with each value's axis angle, no mount applied
    /// (for the calibration from a full turn, calibrate_rosi_mount). Not Ok: `why` says why.
    DeviceStatus collect_lines(double turn_rad, std::vector<RosiLine>& lines, std::string& why);
    const RosiTiming& last_timing() const { return timing_; }
    const LmsSweep& sweep() const { return sweep_; }

private:
    struct Arrival {  ///< one LMS line as read
        ScanLine line;
        double host_s;
        std::size_t dropped;  ///< telegrams the reader had dropped by then
    };
    struct LineTimes {  ///< the fits the values' angles come from
        std::vector<double> k;  ///< each line's count (a lost line leaves a gap)
        LinearMap line_time;    ///< host seconds at a count's arrival, least delayed
        LinearMap host_of_unit; ///< host seconds at a unit time
        double last_report_s = 0.0;  ///< the unit's latest report (its clock)
        double delay_max_s = 0.0;    ///< the latest line beyond line_time
    };
    void read_unit();  ///< the unit's thread: reports stamped on arrival
    double host_now() const;
    /// The fits over the lines and the unit's reports as they are (false: fewer than two reports).
    bool fit_times(const std::vector<Arrival>& arrivals, LineTimes& fit) const;
    /// Value j of line i's axis angle; nullopt with not_yet where the unit has not reported past
    /// it, nullopt alone where it came before the unit's first report.
    /// When a line's sweep ended (host clock), from when its last byte came: less its telegram's
    /// `bytes` on the line and the LMS's latency.
    double sweep_end_s(double last_byte_s, std::size_t bytes) const;
    std::optional<double> value_angle(const LineTimes& fit, const std::vector<Arrival>& arrivals, std::size_t i,
                                      std::size_t j, bool& not_yet) const;
    /// The lines with every value's angle (fallback_rad where the unit never reported near it).
    std::vector<RosiLine> lines_from(const std::vector<Arrival>& arrivals, const LineTimes& fit, double fallback_rad) const;

    RosiScannerConfig config_;
    RosiGeometry geometry_;
    LmsSweep sweep_;
    Lms200 lms_;
    bool started_ = false;
    std::chrono::steady_clock::time_point epoch_;
    std::atomic<bool> interrupted_{false}, quit_{false}, unit_lost_{false};
    RosiTiming timing_;

    mutable std::mutex unit_mutex_;  ///< guards what the unit's thread fills
    std::unique_ptr<SerialPort> unit_port_;
    std::unique_ptr<RotationAngles> angles_;
    std::deque<std::pair<double, double>> unit_clock_;  ///< (unit s, host s at arrival)
    int reports_refused_ = 0;
    std::string last_refusal_;
    std::thread unit_thread_;
};

}  // namespace nbv::drivers
