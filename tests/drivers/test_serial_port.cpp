// The serial line on a pseudo-terminal (openpty): the test holds the device's end, the port the
// line's. Bytes go both ways, a request is answered with ACK and a reply telegram that the
// telegram reader finds, the baud rate changes, silence is a timeout and a closed device end
// (the cable pulled) reads as the device lost; a path that is no serial line is refused by name.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "nbv/drivers/lms/lms2xx_telegram.hpp"
#include "nbv/drivers/lms/serial_port.hpp"

namespace nbv::drivers {
namespace {

/// A pty pair: `device` is the test's end, `path` the line a SerialPort opens.
struct Pty {
    int device = -1, line = -1;
    std::string path;
    Pty() {
        char name[128] = {};
        if (::openpty(&device, &line, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
        path = name;
    }
    ~Pty() {
        if (device >= 0) ::close(device);
        if (line >= 0) ::close(line);
    }
    void send(const std::vector<std::uint8_t>& bytes) const {
        ASSERT_EQ(::write(device, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
    }
    std::vector<std::uint8_t> receive(std::size_t n) const {
        std::vector<std::uint8_t> out(n);
        std::size_t got = 0;
        while (got < n) {
            const ssize_t r = ::read(device, out.data() + got, n - got);
            if (r <= 0) break;
            got += static_cast<std::size_t>(r);
        }
        out.resize(got);
        return out;
    }
};

TEST(SerialPort, ARequestAndItsAnswerCrossAPseudoTerminal) {
    Pty pty;
    SerialPort port(pty.path, 9600);
    EXPECT_EQ(port.baud(), 9600);
    // The host asks for 38400 baud; the device reads the request off the line.
    const std::vector<std::uint8_t> request = lms::encode(lms::switch_mode(lms::OperatingMode::Baud38400));
    ASSERT_EQ(port.write(request, 1.0), DeviceStatus::Ok);
    EXPECT_EQ(pty.receive(request.size()), request);
    // It answers ACK, then its reply, in two pieces; the reader finds both.
    std::vector<std::uint8_t> answer{lms::kAck};
    const std::vector<std::uint8_t> reply = lms::encode({0x80, {0xA0, 0x00, 0x10}});
    answer.insert(answer.end(), reply.begin(), reply.begin() + 4);
    pty.send(answer);
    pty.send({reply.begin() + 4, reply.end()});
    lms::TelegramReader reader;
    std::vector<lms::Received> got;
    std::vector<std::uint8_t> bytes;
    for (int tries = 0; tries < 20 && got.size() < 2; ++tries) {
        bytes.clear();
        if (port.read_some(bytes, 1.0) != DeviceStatus::Ok) continue;
        reader.feed(bytes);
        while (auto r = reader.next()) got.push_back(*r);
    }
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].kind, lms::Received::Kind::Ack);
    EXPECT_EQ(lms::parse_mode_reply(got[1].telegram).error, lms::ReplyError::None);
    // Then the line follows.
    port.set_baud(38400);
    EXPECT_EQ(port.baud(), 38400);
    EXPECT_EQ(line_baud(pty.line), 38400);  // what the device's end of the line sees
    EXPECT_EQ(line_baud(-1), 0);
    port.set_baud(500000);
    EXPECT_THROW(port.set_baud(12345), SerialError);
}

TEST(SerialPort, SilenceIsATimeoutAndAPulledCableTheDeviceLost) {
    Pty pty;
    SerialPort port(pty.path, 38400);
    std::vector<std::uint8_t> bytes;
    EXPECT_EQ(port.read_some(bytes, 0.05), DeviceStatus::Timeout);
    EXPECT_TRUE(bytes.empty());
    // Bytes that were waiting before a request are dropped on request.
    pty.send({0x55, 0x56});
    int queued = 0;  // the pty hands them over asynchronously: wait until the line holds them
    for (int k = 0; k < 1000 && queued < 2; ++k) {
        ::ioctl(pty.line, FIONREAD, &queued);
        if (queued < 2) ::usleep(1000);
    }
    ASSERT_EQ(queued, 2);
    port.discard_input();
    EXPECT_EQ(port.read_some(bytes, 0.05), DeviceStatus::Timeout);
    // The device's end closes (what a USB adapter pulled out does to its tty).
    ::close(pty.device);
    pty.device = -1;
    EXPECT_EQ(port.read_some(bytes, 1.0), DeviceStatus::DeviceLost);
    EXPECT_EQ(port.write(std::vector<std::uint8_t>{0x02}, 0.2), DeviceStatus::DeviceLost);
}

TEST(SerialPort, WhatIsNoSerialLineIsRefusedByName) {
    try {
        SerialPort port("/nonexistent/ttyUSB9", 9600);
        FAIL() << "a missing port opened";
    } catch (const SerialError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos) << e.what();
    }
    try {
        SerialPort port("/dev/null", 9600);
        FAIL() << "/dev/null opened as a serial line";
    } catch (const SerialError& e) {
        EXPECT_NE(std::string(e.what()).find("not a serial line"), std::string::npos) << e.what();
    }
    Pty pty;
    EXPECT_THROW(SerialPort(pty.path, 1234), SerialError);
    EXPECT_TRUE(SerialPort::supported_baud(500000));
    EXPECT_FALSE(SerialPort::supported_baud(0));
}

}  // namespace
}  // namespace nbv::drivers
