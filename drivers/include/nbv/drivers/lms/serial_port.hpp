#pragma once
// A serial line as the LMS200 and its rotation unit use it (termios): raw 8N1, no flow control,
// no echo, at a baud rate set on open and changed later (the LMS200 starts at 9600 and is
// switched to 38400 or 500000). Reads and writes wait at most a given time (poll), so that no
// caller ever blocks on a device that stopped answering; a line that went away (a USB adapter
// unplugged, a pty whose other side closed) reads as DeviceStatus::DeviceLost.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "nbv/engine/sensors.hpp"  // DeviceStatus

namespace nbv::drivers {

/// The port could not be opened or configured: the path and the system's words.
class SerialError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class SerialPort {
public:
    /// Opens `path` at `baud` (one of supported_baud()); throws SerialError naming the path.
    SerialPort(const std::string& path, int baud);
    ~SerialPort();
    SerialPort(const SerialPort&) = delete;
    SerialPort& operator=(const SerialPort&) = delete;

    /// The rates this port sets: 9600, 19200, 38400, 57600, 115200, 230400, 500000.
    static bool supported_baud(int baud);
    /// Changes the line's rate (after the device was told to change its own); SerialError where
    /// the rate is not supported or the driver refuses it.
    void set_baud(int baud);
    int baud() const { return baud_; }

    /// Writes all of `bytes` within `timeout_s`: Ok, Timeout (part may have gone) or DeviceLost.
    DeviceStatus write(std::span<const std::uint8_t> bytes, double timeout_s);
    /// Appends to `out` what arrives within `timeout_s` (returns as soon as some bytes came, at
    /// most `max_bytes`): Ok with bytes, Timeout with none, DeviceLost where the line is gone.
    DeviceStatus read_some(std::vector<std::uint8_t>& out, double timeout_s, std::size_t max_bytes = 4096);
    /// Drops what the line received and has not been read (before a request whose answer
    /// must not be confused with an earlier one's).
    void discard_input();
    const std::string& path() const { return path_; }

private:
    std::string path_;
    int fd_ = -1;
    int baud_ = 0;
};

/// How long `bytes` take on a line at `baud` (8N1: ten bits a byte, the start and stop bits with
/// the eight of data).
inline double serial_time_s(std::size_t bytes, int baud) { return static_cast<double>(bytes) * 10.0 / baud; }

/// The rate the serial line open as `fd` receives at now (one of SerialPort::supported_baud's),
/// 0 for another or for no serial line: what a simulated device on a pty's other end hears.
int line_baud(int fd);

}  // namespace nbv::drivers
