// The LMS200 driver against a simulated unit on a pseudo-terminal (SimulatedLms200), the same
// bytes as on the real line: from power on to 38400 baud, the variant and the stream; a unit an
// earlier session left at 38400; a NAK and a lost answer tried again; a unit that stays silent;
// corrupted lines dropped and counted; the variant; the cable pulled mid-stream.
// Each ends in the right lines or a clear reported fault, never a hang.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "nbv/drivers/lms/lms200.hpp"
#include "nbv/drivers/sim/simulated_lms200.hpp"

namespace nbv::drivers {
namespace {

/// Line k: 361 values from 1 m rising by k mm, every 50th beyond the range.
std::vector<std::uint16_t> scan(int k) {
    std::vector<std::uint16_t> mm(361);
    for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(1000 + 10 * i + k);
    for (std::size_t i = 0; i < mm.size(); i += 50) mm[i] = 0x1FFF;
    return mm;
}

Lms200Config config_for(const SimulatedLms200& unit) {
    Lms200Config c;
    c.port = unit.line_path();
    c.baud = 38400;
    c.answer_timeout_s = 0.3;
    return c;
}

/// The line's k: what scan(k) put at beam 1 (1010 + k mm).
int line_number(const ScanLine& line) { return static_cast<int>(std::lround(*line.ranges_m[1] * 1000.0)) - 1010; }

TEST(Lms200, FromPowerOnToAStreamOfLines) {
    SimulatedLms200 unit(scan, 9600, 0.01);
    Lms200 lms(config_for(unit));
    const LmsAnswer a = lms.start();
    ASSERT_TRUE(a.ok()) << a.why;
    EXPECT_EQ(lms.baud(), 38400);
    EXPECT_EQ(unit.baud(), 38400);
    EXPECT_TRUE(unit.streaming());
    EXPECT_EQ(unit.angle_deg(), 180);
    EXPECT_EQ(unit.resolution_cdeg(), 50);
    int previous = -1;
    for (int n = 0; n < 10; ++n) {
        ScanLine line;
        ASSERT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);
        ASSERT_EQ(line.ranges_m.size(), 361u);
        EXPECT_FALSE(line.ranges_m[0]);  // beyond the range
        const int k = line_number(line);
        EXPECT_GT(k, previous);  // in order (a line may be missed while the driver was away)
        EXPECT_NEAR(*line.ranges_m[360], (1000 + 3600 + k) / 1000.0, 1e-12);
        previous = k;
    }
    const LmsAnswer s = lms.stop();
    ASSERT_TRUE(s.ok()) << s.why;
    EXPECT_FALSE(unit.streaming());
}

TEST(Lms200, AUnitLeftAtTheSessionsRateIsFoundThere) {
    SimulatedLms200 unit(scan, 38400, 0.01);
    Lms200 lms(config_for(unit));
    const LmsAnswer a = lms.start();  // no answer at 9600; at 38400 it answers
    ASSERT_TRUE(a.ok()) << a.why;
    EXPECT_EQ(lms.baud(), 38400);
    ScanLine line;
    EXPECT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);
}

TEST(Lms200, ANakAndALostAnswerAreTriedAgainASilentUnitIsATimeout) {
    {
        SimulatedLms200 unit(scan, 9600, 0.01);
        unit.nak_next(1);
        unit.ignore_next(1);
        Lms200 lms(config_for(unit));
        const LmsAnswer a = lms.start();
        ASSERT_TRUE(a.ok()) << a.why;
    }
    SimulatedLms200 unit(scan, 9600, 0.01);
    unit.ignore_next(1000);
    Lms200Config c = config_for(unit);
    c.answer_timeout_s = 0.05;
    c.retries = 1;
    Lms200 lms(c);
    const LmsAnswer a = lms.start();
    EXPECT_EQ(a.status, DeviceStatus::Timeout);
    EXPECT_NE(a.why.find("no answer at 9600 baud nor at 38400 baud"), std::string::npos) << a.why;
    EXPECT_EQ(unit.baud(), 9600);
}

TEST(Lms200, CorruptedLinesAreDroppedAndCounted) {
    SimulatedLms200 unit(scan, 9600, 0.01);
    Lms200 lms(config_for(unit));
    ASSERT_TRUE(lms.start().ok());
    ScanLine line;
    ASSERT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);
    unit.corrupt_next(3);
    // Lines already on their way come out first; then the three corrupted ones are dropped.
    std::vector<int> numbers{line_number(line)};
    for (int n = 0; n < 50 && lms.dropped().bad_checksums < 3; ++n) {
        ASSERT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);
        numbers.push_back(line_number(line));
    }
    EXPECT_GE(lms.dropped().bad_checksums, 3u);
    ASSERT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);
    numbers.push_back(line_number(line));
    const int missing = numbers.back() - numbers.front() + 1 - static_cast<int>(numbers.size());
    EXPECT_GE(missing, 3);  // they never came out as lines
}

TEST(Lms200, TheVariantIsSetAndOneTheUnitHasNotIsRefusedByName) {
    SimulatedLms200 unit(scan, 9600, 0.01);
    Lms200Config c = config_for(unit);
    c.angle_deg = 100;
    c.resolution_cdeg = 25;
    Lms200 lms(c);
    ASSERT_TRUE(lms.start().ok());
    EXPECT_EQ(unit.angle_deg(), 100);
    EXPECT_EQ(unit.resolution_cdeg(), 25);
    ScanLine line;
    EXPECT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);  // (the unit sends 361 values whatever its variant)
    Lms200Config bad = c;
    bad.resolution_cdeg = 30;
    try {
        Lms200 refused(bad);
        ADD_FAILURE() << "a variant of 0.3 deg was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("30 hundredths"), std::string::npos) << e.what();
    }
}

TEST(Lms200, RemissionWhereTheUnitHasItAndARefusalWhereItHasNot) {
    // An LMS 291-S14 at 1 deg (181 values: with remission a whole line fits one telegram):
    // line k's ranges are 1000 + 10 i + k mm, its remission k + i (mod 256).
    const auto scan181 = [](int k) {
        std::vector<std::uint16_t> mm(181);
        for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(1000 + 10 * i + k);
        return mm;
    };
    SimulatedLms200 fast(scan181, 9600, 0.01);
    fast.set_reflectivity([](int k) {
        std::vector<std::uint8_t> r(181);
        for (std::size_t i = 0; i < r.size(); ++i) r[i] = static_cast<std::uint8_t>((k + i) % 256);
        return r;
    });
    Lms200Config c = config_for(fast);
    c.resolution_cdeg = 100;
    c.reflectivity = true;
    Lms200 lms(c);
    const LmsAnswer a = lms.start();
    ASSERT_TRUE(a.ok()) << a.why;
    ScanLine line;
    ASSERT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);
    ASSERT_EQ(line.remission.size(), 181u);
    const int k = line_number(line);
    EXPECT_NEAR(line.remission[100], ((k + 100) % 256) / 255.0f, 1e-6);
    // A standard LMS200 has no remission: the start says so.
    SimulatedLms200 standard(scan181, 9600, 0.01);
    Lms200Config s = config_for(standard);
    s.resolution_cdeg = 100;
    s.reflectivity = true;
    Lms200 plain(s);
    const LmsAnswer refused = plain.start();
    EXPECT_TRUE(refused.refused);
    EXPECT_NE(refused.why.find("only the LMS 211 / 221 / 291-S14"), std::string::npos) << refused.why;
    // 361 values with remission do not fit a telegram (812 bytes): refused before anything is sent.
    Lms200Config wide = config_for(standard);
    wide.reflectivity = true;
    EXPECT_THROW(Lms200{wide}, std::invalid_argument);
}

TEST(Lms200, ThePulledCableEndsTheStreamAsTheDeviceLost) {
    SimulatedLms200 unit(scan, 9600, 0.01);
    Lms200 lms(config_for(unit));
    ASSERT_TRUE(lms.start().ok());
    ScanLine line;
    ASSERT_EQ(lms.next_line(line, 2.0), DeviceStatus::Ok);
    unit.unplug();
    DeviceStatus s = DeviceStatus::Ok;
    for (int n = 0; n < 100 && s == DeviceStatus::Ok; ++n) s = lms.next_line(line, 1.0);  // what was in flight
    EXPECT_EQ(s, DeviceStatus::DeviceLost);
    EXPECT_EQ(lms.stop().status, DeviceStatus::DeviceLost);
}

}  // namespace
}  // namespace nbv::drivers
