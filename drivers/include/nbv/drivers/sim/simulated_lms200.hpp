#pragma once
// A simulated SICK LMS200 on a pseudo-terminal: it speaks the unit's telegrams (lms2xx_telegram)
// on the device end of a pty, so that a driver opens line_path() as it would /dev/ttyUSB0. It
// starts as a unit does after power on (9600 baud, values on request, 180 deg at 0.5 deg) unless
// told otherwise, answers mode switches, variant switches and requests for values with ACK and
// its reply, NAKs what it does not know, and in continuous output sends one scan line every
// line_period_s. It hears only what arrives at its own rate: bytes sent at another (the line's
// termios speed differs) are lost, as on a real line. Faults for tests: the next replies
// corrupted, NAKed or not answered at all, the stream's next lines corrupted, and the cable
// pulled (the device end closed). lines are sent one line period apart; with pace_lines a line's bytes arrive
// their time at the baud rate after its sweep ends.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace nbv::drivers {

class SimulatedLms200 {
public:
    /// `scan_mm(k)`: line k's values in millimetres (13 bits, flags in the top three), as many
    /// as the variant has (361 for 180 deg at 0.5 deg). Throws std::runtime_error where no pty
    /// can be made.
    SimulatedLms200(std::function<std::vector<std::uint16_t>(int line)> scan_mm, int baud = 9600,
                    double line_period_s = 1.0 / 75.0);
    /// A steady mirror: line k's sweep ends at the given time, one line period after the one
    /// before, however late the simulator's thread gets to it (a RoSi's truth is cast at it).
    using TimedScan = std::function<std::vector<std::uint16_t>(int line, std::chrono::steady_clock::time_point sweep_end)>;
    SimulatedLms200(TimedScan scan_mm, int baud, double line_period_s);
    ~SimulatedLms200();
    SimulatedLms200(const SimulatedLms200&) = delete;
    SimulatedLms200& operator=(const SimulatedLms200&) = delete;

    const std::string& line_path() const;
    int baud() const { return baud_.load(); }
    bool streaming() const { return streaming_.load(); }
    int angle_deg() const { return angle_deg_.load(); }
    int resolution_cdeg() const { return resolution_cdeg_.load(); }
    int lines_sent() const { return lines_sent_.load(); }

    /// Faults: the next n requests answered NAK / not at all; the next n replies or stream
    /// lines sent with a bit flipped; the device end closed now.
    void nak_next(int n) { nak_.store(n); }
    void ignore_next(int n) { ignore_.store(n); }
    void corrupt_next(int n) { corrupt_.store(n); }
    void unplug();
    /// The unit has remission (an LMS 291-S14): `f(k)` gives line k's values' remission (0-255),
    /// called right after its ranges; mode 0x50 then streams 0xC4 replies. Without it the unit
    /// refuses mode 0x50, as a standard LMS200 does. Set before a driver starts it.
    void set_reflectivity(std::function<std::vector<std::uint8_t>(int line)> f) { reflectivity_ = std::move(f); }
    /// Stream lines take their time on the line (10 bits a byte at the unit's rate) before they
    /// arrive, as on a real one; off by default (the protocol tests want no wait).
    void pace_lines(bool on) { pace_.store(on); }

private:
    void run();
    void handle(const std::vector<std::uint8_t>& body);
    void send(std::vector<std::uint8_t> bytes);
    bool line_at_my_rate() const;

    TimedScan scan_mm_;
    std::function<std::vector<std::uint8_t>(int)> reflectivity_;
    std::atomic<bool> with_reflectivity_{false};  ///< streaming 0xC4
    double line_period_s_;
    std::unique_ptr<struct Pty> pty_;  ///< our end, and the line's held open to read its speed
    std::atomic<int> baud_;
    std::atomic<bool> streaming_{false};
    std::atomic<int> angle_deg_{180}, resolution_cdeg_{50}, lines_sent_{0};
    std::atomic<int> nak_{0}, ignore_{0}, corrupt_{0};
    std::atomic<bool> quit_{false}, pace_{false};
    std::mutex write_mutex_;
    std::thread thread_;
};

}  // namespace nbv::drivers
