#include "nbv/drivers/lms/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace nbv::drivers {
namespace {

struct Rate {
    int baud;
    speed_t speed;
};
constexpr Rate kRates[] = {{9600, B9600},     {19200, B19200},   {38400, B38400},  {57600, B57600},
                           {115200, B115200}, {230400, B230400}, {500000, B500000}};

speed_t speed_of(int baud) {
    for (const Rate& r : kRates) {
        if (r.baud == baud) return r.speed;
    }
    return B0;
}

std::string system_words() { return std::strerror(errno); }

int milliseconds(double seconds) {
    if (!(seconds > 0)) return 0;
    return static_cast<int>(std::min(std::ceil(seconds * 1000.0), 1e9));
}

}  // namespace

bool SerialPort::supported_baud(int baud) { return speed_of(baud) != B0; }

int line_baud(int fd) {
    termios t{};
    if (::tcgetattr(fd, &t) != 0) return 0;
    const speed_t speed = ::cfgetispeed(&t);
    for (const Rate& r : kRates) {
        if (r.speed == speed) return r.baud;
    }
    return 0;
}

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
    if (!supported_baud(baud)) {
        throw SerialError("serial port " + path + ": " + std::to_string(baud) + " baud is not supported");
    }
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw SerialError("serial port " + path + ": cannot open it: " + system_words());
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) {
        const std::string why = system_words();
        ::close(fd_);
        throw SerialError("serial port " + path + ": not a serial line: " + why);
    }
    ::cfmakeraw(&t);  // 8 data bits, no parity, no echo, no line editing
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
    t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
        const std::string why = system_words();
        ::close(fd_);
        throw SerialError("serial port " + path + ": cannot make it a raw line: " + why);
    }
    try {
        set_baud(baud);
    } catch (...) {
        ::close(fd_);
        throw;
    }
}

SerialPort::~SerialPort() {
    if (fd_ >= 0) ::close(fd_);
}

void SerialPort::set_baud(int baud) {
    const speed_t speed = speed_of(baud);
    if (speed == B0) throw SerialError("serial port " + path_ + ": " + std::to_string(baud) + " baud is not supported");
    termios t{};
    if (::tcgetattr(fd_, &t) != 0 || ::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
        ::tcsetattr(fd_, TCSADRAIN, &t) != 0) {
        throw SerialError("serial port " + path_ + ": cannot set " + std::to_string(baud) + " baud: " + system_words());
    }
    baud_ = baud;
}

DeviceStatus SerialPort::write(std::span<const std::uint8_t> bytes, double timeout_s) {
    using clock = std::chrono::steady_clock;
    const auto deadline = clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
    std::size_t sent = 0;
    while (sent < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + sent, bytes.size() - sent);
        if (n > 0) {
            sent += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno != EAGAIN && errno != EINTR) return DeviceStatus::DeviceLost;
        const double left = std::chrono::duration<double>(deadline - clock::now()).count();
        if (left <= 0) return DeviceStatus::Timeout;
        pollfd p{fd_, POLLOUT, 0};
        const int r = ::poll(&p, 1, milliseconds(left));
        if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) return DeviceStatus::DeviceLost;
    }
    return DeviceStatus::Ok;
}

DeviceStatus SerialPort::read_some(std::vector<std::uint8_t>& out, double timeout_s, std::size_t max_bytes) {
    pollfd p{fd_, POLLIN, 0};
    int r = 0;
    do {
        r = ::poll(&p, 1, milliseconds(timeout_s));
    } while (r < 0 && errno == EINTR);
    if (r < 0) return DeviceStatus::DeviceLost;
    if (r == 0) return DeviceStatus::Timeout;
    if (!(p.revents & POLLIN) && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) return DeviceStatus::DeviceLost;
    const std::size_t before = out.size();
    out.resize(before + max_bytes);
    const ssize_t n = ::read(fd_, out.data() + before, max_bytes);
    if (n <= 0) {
        out.resize(before);
        // Readable but nothing to read: the other side is gone (a pty's master closed: EIO).
        if (n == 0 || (errno != EAGAIN && errno != EINTR)) return DeviceStatus::DeviceLost;
        return DeviceStatus::Timeout;
    }
    out.resize(before + static_cast<std::size_t>(n));
    return DeviceStatus::Ok;
}

void SerialPort::discard_input() { ::tcflush(fd_, TCIFLUSH); }

}  // namespace nbv::drivers
