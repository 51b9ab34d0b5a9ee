#pragma once
// A mobile base on a pseudo-terminal speaking docs/BASE_PROTOCOL.md, driving a MobileBase (the
// simulator's): "T" and "R" run the motion and answer "D", "B" (a contact) or "X"; "O" reports
// the base's odometry every odometry_period_s and after each motion. Faults for tests: motions
// left unanswered, the cable pulled.
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

class SimulatedLineBase {
public:
    /// Throws std::runtime_error where no pty can be made.
    explicit SimulatedLineBase(MobileBase& base, double odometry_period_s = 0.05);
    ~SimulatedLineBase();
    SimulatedLineBase(const SimulatedLineBase&) = delete;
    SimulatedLineBase& operator=(const SimulatedLineBase&) = delete;

    const std::string& line_path() const;
    void ignore_motions(bool on) { ignore_.store(on); }
    int stops_heard() const { return stops_.load(); }
    void unplug();

private:
    void run();
    void report_odometry();
    void answer(const std::string& line);

    MobileBase& base_;
    double odometry_period_s_;
    std::unique_ptr<struct Pty> pty_;
    std::atomic<bool> ignore_{false}, quit_{false};
    std::atomic<int> stops_{0};
    std::thread thread_;
};

}  // namespace nbv::drivers
