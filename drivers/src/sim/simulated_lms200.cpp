#include "nbv/drivers/sim/simulated_lms200.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "nbv/drivers/lms/lms2xx_telegram.hpp"
#include "nbv/drivers/lms/serial_port.hpp"  // line_baud, serial_time_s
#include "pty.hpp"

namespace nbv::drivers {
namespace {

using clock = std::chrono::steady_clock;
constexpr std::uint8_t kStatus = 0x10;  // the unit's status byte: no fault

}  // namespace

SimulatedLms200::SimulatedLms200(std::function<std::vector<std::uint16_t>(int)> scan_mm, int baud, double line_period_s)
    : SimulatedLms200(TimedScan([f = std::move(scan_mm)](int k, clock::time_point) { return f(k); }), baud, line_period_s) {}

SimulatedLms200::SimulatedLms200(TimedScan scan_mm, int baud, double line_period_s)
    : scan_mm_(std::move(scan_mm)), line_period_s_(line_period_s), baud_(baud) {
    if (!lms::baud_mode(baud) || !(line_period_s > 0)) {
        throw std::invalid_argument("simulated LMS200: baud 9600, 19200, 38400 or 500000 and a positive line period");
    }
    pty_ = std::make_unique<Pty>(Pty::open("simulated LMS200"));
    thread_ = std::thread([this] { run(); });
}

SimulatedLms200::~SimulatedLms200() { unplug(); }

void SimulatedLms200::unplug() {
    quit_.store(true);
    if (thread_.joinable()) thread_.join();
    pty_->close();
}

const std::string& SimulatedLms200::line_path() const { return pty_->path; }

bool SimulatedLms200::line_at_my_rate() const {
    return line_baud(pty_->line) == baud_.load();
}

void SimulatedLms200::send(std::vector<std::uint8_t> bytes) {
    int expected = corrupt_.load();
    while (expected > 0 && bytes.size() > 6 && !corrupt_.compare_exchange_weak(expected, expected - 1)) {
    }
    if (expected > 0 && bytes.size() > 6) bytes[5] ^= 0x04;
    const std::lock_guard<std::mutex> lock(write_mutex_);
    std::size_t sent = 0;
    while (sent < bytes.size() && !quit_.load()) {
        const ssize_t n = ::write(pty_->device, bytes.data() + sent, bytes.size() - sent);
        if (n > 0) {
            sent += static_cast<std::size_t>(n);
            continue;
        }
        // A full line (nobody reads it): wait a little for room, then the rest is lost, as a
        // unit's output is.
        pollfd p{pty_->device, POLLOUT, 0};
        if (errno != EAGAIN || ::poll(&p, 1, 50) <= 0) return;
    }
}

void SimulatedLms200::handle(const std::vector<std::uint8_t>& body) {
    if (ignore_.load() > 0) {
        ignore_.fetch_sub(1);
        return;
    }
    if (nak_.load() > 0) {
        nak_.fetch_sub(1);
        send({lms::kNak});
        return;
    }
    const auto reply = [&](std::vector<std::uint8_t> reply_body) {
        std::vector<std::uint8_t> out{lms::kAck};
        const std::vector<std::uint8_t> t = lms::encode({lms::kReplyBit, std::move(reply_body)});
        out.insert(out.end(), t.begin(), t.end());
        send(std::move(out));
    };
    const std::uint8_t command = body.front();
    if (command == 0x20 && body.size() >= 2) {
        const std::uint8_t mode = body[1];
        const int rate = lms::mode_baud(mode).value_or(0);
        bool ok = rate > 0 || mode == 0x24 || mode == 0x25;
        if (mode == 0x00) ok = body.size() == 10 && std::memcmp(&body[2], "SICK_LMS", 8) == 0;
        if (mode == 0x50) ok = reflectivity_ && body.size() == 6;  // a standard LMS200 has no remission
        if (mode == 0x24 || (mode == 0x50 && ok)) streaming_.store(true), with_reflectivity_.store(mode == 0x50);
        if (mode == 0x25) streaming_.store(false);
        reply({0xA0, static_cast<std::uint8_t>(ok ? 0x00 : 0x01), kStatus});
        if (rate > 0) {
            ::tcdrain(pty_->device);
            baud_.store(rate);  // the reply went at the old rate; from now on it hears only this one
        }
    } else if (command == 0x3B && body.size() >= 5) {
        const int angle = body[1] | (body[2] << 8), resolution = body[3] | (body[4] << 8);
        const bool ok = lms::valid_variant(angle, resolution);
        if (ok) angle_deg_.store(angle), resolution_cdeg_.store(resolution);
        const int a = angle_deg_.load(), r = resolution_cdeg_.load();
        reply({0xBB, static_cast<std::uint8_t>(ok ? 0x01 : 0x00), static_cast<std::uint8_t>(a & 0xFF),
               static_cast<std::uint8_t>(a >> 8), static_cast<std::uint8_t>(r & 0xFF), static_cast<std::uint8_t>(r >> 8),
               kStatus});
    } else if (command == 0x30) {
        const lms::Telegram t = lms::measured_values_reply(scan_mm_(lines_sent_.fetch_add(1), clock::now()), kStatus);
        std::vector<std::uint8_t> out{lms::kAck};
        const std::vector<std::uint8_t> bytes = lms::encode(t);
        out.insert(out.end(), bytes.begin(), bytes.end());
        send(std::move(out));
    } else {
        send({lms::kNak});
    }
}

void SimulatedLms200::run() {
    lms::TelegramReader reader;
    const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(line_period_s_));
    clock::time_point next_line = clock::now() + period;
    std::vector<std::uint8_t> bytes(4096);
    while (!quit_.load()) {
        int wait_ms = 20;
        if (streaming_.load()) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next_line - clock::now()).count();
            wait_ms = static_cast<int>(std::clamp<long long>(left, 0, 20));
        }
        pollfd p{pty_->device, POLLIN, 0};
        if (::poll(&p, 1, wait_ms) > 0 && (p.revents & POLLIN)) {
            const ssize_t n = ::read(pty_->device, bytes.data(), bytes.size());
            // Bytes sent at another rate than the unit's arrive as noise: lost.
            if (n > 0 && line_at_my_rate()) reader.feed({bytes.data(), static_cast<std::size_t>(n)});
            while (auto r = reader.next()) {
                if (r->kind == lms::Received::Kind::Telegram) handle(r->telegram.body);
            }
        }
        if (!streaming_.load()) {
            next_line = clock::now() + period;
        } else if (clock::now() >= next_line) {
            if (line_at_my_rate()) {
                const int k = lines_sent_.fetch_add(1);
                const std::vector<std::uint16_t> mm = scan_mm_(k, next_line);
                std::vector<std::uint8_t> line =
                    lms::encode(with_reflectivity_.load() ? lms::range_and_reflectivity_reply(mm, reflectivity_(k), 0, kStatus)
                                                          : lms::measured_values_reply(mm, kStatus));
                // A line leaves the unit at its baud rate: its last byte arrives that much later.
                if (pace_.load()) {
                    std::this_thread::sleep_until(next_line + std::chrono::duration_cast<clock::duration>(
                                                                  std::chrono::duration<double>(serial_time_s(line.size(), baud_.load()))));
                }
                send(std::move(line));
            }
            next_line += period;
        }
    }
}

}  // namespace nbv::drivers
