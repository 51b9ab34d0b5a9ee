#pragma once
// The SICK LMS200 on a serial line: brought from its power-on state (9600 baud, values on
// request) to the configured rate and variant and to continuous output, then read one scan
// line at a time, each stamped on arrival. Every request waits at most answer_timeout_s for
// the unit's ACK and reply and is tried again up to `retries` times (a NAK too). A unit that
// does not answer is a Timeout, a line that went away DeviceLost, a request the unit refuses
// says so: the caller (the RoSi assembly, the mission) decides; nothing here blocks longer than
// it was allowed.
#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "nbv/drivers/lms/lms2xx_telegram.hpp"
#include "nbv/drivers/lms/serial_port.hpp"

namespace nbv::drivers {

struct Lms200Config {
    std::string port;              ///< the serial device (/dev/ttyUSB0)
    int baud = 38400;              ///< the session's rate: 9600, 19200, 38400 or 500000
    int angle_deg = 180;           ///< the variant: 100 or 180 deg ...
    int resolution_cdeg = 50;      ///< ... at 25, 50 or 100 hundredths of a degree
    double answer_timeout_s = 0.5; ///< for a request's ACK and its reply, each try
    int retries = 2;               ///< more tries of a request after the first
    /// Stream remission with the ranges (mode 0x50, reply 0xC4): the LMS 211 / 221 / 291-S14
    /// have it; a standard LMS200 refuses it, and start() says so.
    bool reflectivity = false;
};

/// How a request to the unit ended.
struct LmsAnswer {
    DeviceStatus status = DeviceStatus::Ok;
    bool refused = false;  ///< the unit answered, and said no
    std::string why;       ///< what failed, in words ("" when ok)
    bool ok() const { return status == DeviceStatus::Ok && !refused; }
};

/// One scan line as it arrived.
struct ScanLine {
    std::vector<std::optional<double>> ranges_m;  ///< nullopt where the unit measured nothing
    std::vector<std::uint8_t> flags;              ///< per value: field A, field B, dazzle bits
    std::vector<float> remission;                 ///< per value in [0, 1] (NaN: none); empty without reflectivity
    int partial_scan = 0;
    std::size_t bytes = 0;                        ///< its telegram on the line, framing and checksum included
    std::chrono::steady_clock::time_point received;  ///< when its last byte was read from the line
};

class Lms200 {
public:
    /// Opens the port at 9600 baud (the unit's power-on rate); bad values are refused
    /// (std::invalid_argument naming them), the port may throw SerialError.
    explicit Lms200(Lms200Config config);

    /// To the configured rate (trying at that rate too, for a unit an earlier session left
    /// there), the variant, and continuous output.
    LmsAnswer start();
    /// The next scan line within timeout_s (Timeout where none came; telegrams with a bad
    /// checksum are dropped and counted in dropped()).
    DeviceStatus next_line(ScanLine& line, double timeout_s);
    /// Drops what arrived and was not read (the stream's lines from before a new image).
    void discard_pending();
    /// Back to values on request: the stream stops.
    LmsAnswer stop();
    const lms::TelegramReader::Dropped& dropped() const { return reader_.dropped(); }
    int baud() const { return port_.baud(); }

private:
    /// Sends `request` and waits for its reply (the command with bit 7 set), ACK first.
    LmsAnswer ask(const lms::Telegram& request, lms::Telegram& reply);
    /// The next item the reader finds before `deadline`.
    DeviceStatus receive(lms::Received& item, std::chrono::steady_clock::time_point deadline);
    /// Sends a mode switch (command 0x20) and checks its reply (0xA0); `what` names the mode.
    LmsAnswer switch_to(const lms::Telegram& request, const char* what);

    Lms200Config config_;
    SerialPort port_;
    lms::TelegramReader reader_;
    /// The pieces read and not yet parsed: the count of bytes fed by each one's end, and when
    /// it came (a line parsed late, after bytes a false header held, keeps its arrival).
    std::deque<std::pair<std::uint64_t, std::chrono::steady_clock::time_point>> pieces_;
    std::uint64_t fed_ = 0;
    std::chrono::steady_clock::time_point arrived_;
};

}  // namespace nbv::drivers
