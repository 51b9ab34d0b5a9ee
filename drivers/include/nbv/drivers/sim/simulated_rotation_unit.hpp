#pragma once
// A simulated rotation unit on a pseudo-terminal (the RoSi's turning mount, rotation_unit.hpp's
// protocol): it turns at a constant speed with a small wobble and reports on the pty's device end
// either "A <ticks> <micros>" every report_period_s (an encoder unit) or "I <micros>" at each index
// pulse (a constant-speed unit). Its microsecond clock runs on its own: from start_micros, off the
// host's by drift_ppm and wrapping at 2^32. true_angle_rad gives the truth for tests (the angle of
// the scan plane at any steady-clock time) and what the simulated LMS200's lines are cast at.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

namespace nbv::drivers {

struct SimRotationUnitConfig {
    enum class Kind { Encoder, Index } kind = Kind::Encoder;
    double turn_period_s = 4.8;         ///< one full turn (the RoSi: a half turn per image)
    double wobble = 0.02;               ///< speed wobble's amplitude, as a share of the speed
    double wobble_period_s = 1.3;
    std::uint32_t ticks_per_turn = 4096;
    double report_period_s = 0.02;      ///< an encoder unit's reports
    std::uint32_t start_micros = 4294967295u - 1500000u;  ///< its clock wraps 1.5 s in
    double drift_ppm = 60.0;            ///< its clock runs this much fast
    int baud = 115200;                  ///< reports take 10 bits a byte at this rate
};

class SimulatedRotationUnit {
public:
    /// Starts turning now (angle 0). Throws std::runtime_error where no pty can be made.
    explicit SimulatedRotationUnit(SimRotationUnitConfig config = {});
    ~SimulatedRotationUnit();
    SimulatedRotationUnit(const SimulatedRotationUnit&) = delete;
    SimulatedRotationUnit& operator=(const SimulatedRotationUnit&) = delete;

    const std::string& line_path() const;
    /// The axis angle [rad, unwrapped] at steady-clock time t.
    double true_angle_rad(std::chrono::steady_clock::time_point t) const;
    int reports_sent() const { return reports_.load(); }
    /// Faults: reports stop (the unit silent) or go on; the device end closed.
    void silence(bool on) { silent_.store(on); }
    void unplug();

private:
    void run();
    std::uint32_t micros_at(std::chrono::steady_clock::time_point t) const;

    SimRotationUnitConfig config_;
    std::chrono::steady_clock::time_point start_;
    std::unique_ptr<struct Pty> pty_;
    std::atomic<int> reports_{0};
    std::atomic<bool> silent_{false}, quit_{false};
    std::thread thread_;
};

}  // namespace nbv::drivers
