#pragma once
// A mobile base behind the engine's MobileBase over a serial line, in a small text protocol
// (docs/BASE_PROTOCOL.md): the host sends "T <metres>", "R <radians>" or "S" (stop); the base
// streams "O <x_m> <y_m> <yaw_rad> <micros>" (its odometry from its own zero) and answers each
// motion with "D <moved>" (done), "B <moved_m> <after_m> <bearing_rad>" (a contact stopped it) or
// "X <moved> <words>" (it could not). Every motion waits at most its time at the configured speed
// and a margin, then stops the base and says so; a lost line is DeviceLost; interrupt() stops the
// motion under way within 0.1 s. Lines are read on their own thread, stamped on arrival.
#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "nbv/drivers/lms/serial_port.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

/// The base's own odometry report ("O"): its pose from its own zero and its clock.
struct BaseReading {
    Pose2 pose;
    double clock_s = 0.0;
};

struct LineBaseConfig {
    std::string port;                 ///< the base's serial line
    int baud = 115200;
    Pose2 start;                      ///< where the robot was placed (the odometry's origin in the map)
    double max_speed_mps = 1.0;       ///< for a motion's longest wait
    double max_turn_rate_rad_s = 1.5708;
    double answer_margin_s = 2.0;     ///< added to a motion's time at those speeds
};

class LineBase final : public MobileBase {
public:
    /// Opens the line (SerialError naming it; std::invalid_argument for bad values).
    explicit LineBase(LineBaseConfig config);
    ~LineBase() override;
    LineBase(const LineBase&) = delete;
    LineBase& operator=(const LineBase&) = delete;

    MotionResult rotate(double angle_rad) override;
    MotionResult translate(double distance_m) override;
    Pose2 odometry() const override;
    /// The base's last report as it gave it (nullopt before the first): what a resumed mission
    /// measures the motion since its checkpoint by.
    std::optional<BaseReading> reading() const;
    double time_s() const override;
    void interrupt() override { interrupted_.store(true); }
    int lines_refused() const;

private:
    struct Reply {  ///< a motion's answer
        char kind;  ///< 'D', 'B' or 'X'
        double moved = 0.0, after_m = -1.0, bearing_rad = 0.0;
        std::string words = {};
    };
    void read();  ///< the line's thread
    bool take(const std::string& line);
    MotionResult move(char command, double amount, double expected_s);

    LineBaseConfig config_;
    SerialPort port_;
    std::chrono::steady_clock::time_point epoch_;
    std::atomic<bool> interrupted_{false}, quit_{false}, lost_{false};
    mutable std::mutex mutex_;
    std::optional<Pose2> first_odometry_, last_odometry_;
    double last_clock_s_ = 0.0;  ///< the last report's
    std::deque<Reply> replies_;
    int refused_ = 0;
    std::thread thread_;
};

}  // namespace nbv::drivers
