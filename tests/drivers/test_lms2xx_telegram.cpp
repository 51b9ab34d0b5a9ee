// The LMS2xx telegram layer on the bytes a unit and a host exchange: the manual's checksum on
// telegrams whose bytes are widely published, a round trip of every request and reply, and a
// stream cut into pieces, with garbage before STX, a wrong checksum, dropped bytes and an STX
// inside the data, each ending in the right telegrams and counts.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "nbv/drivers/lms/lms2xx_telegram.hpp"

namespace nbv::drivers::lms {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::vector<Received> read_all(TelegramReader& reader) {
    std::vector<Received> out;
    while (auto r = reader.next()) out.push_back(*r);
    return out;
}

TEST(Lms2xxTelegram, TheManualsChecksumOnWellKnownTelegrams) {
    // The mode switches every LMS200 tutorial sends: 9600, 38400 and 500k baud, streaming.
    EXPECT_EQ(encode(switch_mode(OperatingMode::Baud9600)), (Bytes{0x02, 0x00, 0x02, 0x00, 0x20, 0x42, 0x52, 0x08}));
    EXPECT_EQ(encode(switch_mode(OperatingMode::Baud38400)), (Bytes{0x02, 0x00, 0x02, 0x00, 0x20, 0x40, 0x50, 0x08}));
    EXPECT_EQ(encode(switch_mode(OperatingMode::Baud500k)), (Bytes{0x02, 0x00, 0x02, 0x00, 0x20, 0x48, 0x58, 0x08}));
    EXPECT_EQ(encode(switch_mode(OperatingMode::ContinuousOutput)),
              (Bytes{0x02, 0x00, 0x02, 0x00, 0x20, 0x24, 0x34, 0x08}));
    // A telegram's checksum over itself with the CRC appended is what the unit checks against.
    const Bytes b = encode(set_variant(180, 50));
    EXPECT_EQ(b.size(), 4u + 5u + 2u);
    EXPECT_EQ(crc16({b.data(), b.size() - 2}), static_cast<std::uint16_t>(b[b.size() - 2] | (b.back() << 8)));
}

TEST(Lms2xxTelegram, RequestsAndRepliesRoundTrip) {
    const Telegram install = switch_mode(OperatingMode::Installation);
    EXPECT_EQ(install.body.size(), 10u);  // command, mode, "SICK_LMS"
    EXPECT_THROW(switch_mode(OperatingMode::Installation, 0, "short"), std::invalid_argument);
    EXPECT_THROW(set_variant(90, 50), std::invalid_argument);
    EXPECT_THROW(set_variant(180, 25), std::invalid_argument);  // 0.25 deg only over 100 deg
    EXPECT_EQ(baud_mode(19200), OperatingMode::Baud19200);
    EXPECT_FALSE(baud_mode(115200));
    EXPECT_EQ(mode_baud(static_cast<std::uint8_t>(OperatingMode::Baud500k)), 500000);
    EXPECT_FALSE(mode_baud(static_cast<std::uint8_t>(OperatingMode::ContinuousOutput)));
    EXPECT_TRUE(valid_variant(100, 25));
    EXPECT_FALSE(valid_variant(180, 25));
    EXPECT_EQ(request_values().body, (Bytes{0x30, 0x01}));

    // Replies as a unit sends them: the mode accepted, then refused; the variant set.
    EXPECT_EQ(parse_mode_reply({0x80, {0xA0, 0x00, 0x10}}).error, ReplyError::None);
    EXPECT_EQ(parse_mode_reply({0x80, {0xA0, 0x01, 0x10}}).error, ReplyError::Refused);
    EXPECT_EQ(parse_mode_reply({0x80, {0xBB, 0x00, 0x10}}).error, ReplyError::WrongCommand);
    EXPECT_EQ(parse_mode_reply({0x80, {0xA0}}).error, ReplyError::TooShort);
    const VariantReply v = parse_variant_reply({0x80, {0xBB, 0x01, 180, 0, 50, 0, 0x10}});
    EXPECT_EQ(v.error, ReplyError::None);
    EXPECT_EQ(v.angle_deg, 180);
    EXPECT_EQ(v.resolution_cdeg, 50);

    // 361 values (180 deg at 0.5 deg), one beyond the range, one dazzled (flag bit 15).
    std::vector<std::uint16_t> mm(361);
    for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(500 + 20 * i);
    mm[7] = 0x1FFF;
    mm[9] = static_cast<std::uint16_t>(1234 | 0x8000);
    const Bytes bytes = encode(measured_values_reply(mm, 0x10, 0, 2));
    TelegramReader reader;
    reader.feed(bytes);
    const std::vector<Received> got = read_all(reader);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].telegram.address, 0x80);
    const MeasuredValues m = parse_measured_values(got[0].telegram);
    ASSERT_EQ(m.error, ReplyError::None);
    EXPECT_EQ(m.unit, MeasuredValues::Unit::Millimetre);
    EXPECT_EQ(m.partial_scan, 2);
    ASSERT_EQ(m.ranges.size(), 361u);
    EXPECT_NEAR(*m.range_m(0), 0.5, 1e-12);
    EXPECT_NEAR(*m.range_m(360), 7.7, 1e-12);
    EXPECT_FALSE(m.range_m(7));               // no measurement
    EXPECT_NEAR(*m.range_m(9), 1.234, 1e-12);  // the range without its flag
    EXPECT_EQ(m.flags[9], 0x04);
    EXPECT_EQ(m.status, 0x10);
    // A count that does not fit the reply's length.
    Telegram cut = measured_values_reply(mm);
    cut.body.erase(cut.body.end() - 5, cut.body.end() - 1);
    EXPECT_EQ(parse_measured_values(cut).error, ReplyError::CountMismatch);
}

TEST(Lms2xxTelegram, RangesWithRemissionRoundTripAndBadBlocksAreRefused) {
    EXPECT_EQ(stream_range_and_reflectivity(1, 361).body, (Bytes{0x20, 0x50, 1, 0, 0x69, 0x01}));
    EXPECT_THROW(stream_range_and_reflectivity(0, 10), std::invalid_argument);
    EXPECT_THROW(stream_range_and_reflectivity(20, 10), std::invalid_argument);
    // 181 values (1 deg), remission for values 10 .. 99.
    std::vector<std::uint16_t> mm(181, 2500);
    std::vector<std::uint8_t> remission(90);
    for (std::size_t i = 0; i < remission.size(); ++i) remission[i] = static_cast<std::uint8_t>(2 * i + 3);
    const Telegram t = range_and_reflectivity_reply(mm, remission, 10, 0x10);
    EXPECT_EQ(t.command(), 0xC4);
    TelegramReader reader;
    reader.feed(encode(t));
    const std::vector<Received> got = read_all(reader);
    ASSERT_EQ(got.size(), 1u);
    const MeasuredValues m = parse_measured_values(got[0].telegram);
    ASSERT_EQ(m.error, ReplyError::None);
    ASSERT_EQ(m.ranges.size(), 181u);
    EXPECT_NEAR(*m.range_m(50), 2.5, 1e-12);
    EXPECT_FALSE(m.remission(9));
    EXPECT_NEAR(*m.remission(10), 3 / 255.0f, 1e-7);
    EXPECT_NEAR(*m.remission(99), 181 / 255.0f, 1e-7);
    EXPECT_FALSE(m.remission(100));
    EXPECT_EQ(m.status, 0x10);
    // A remission block whose count is not its indices' span, or that runs past the line.
    Telegram bad = t;
    bad.body[1 + 2 + 2 * 181 + 2] = 12;  // first index 12 (1-based): 88 values, the count says 90
    EXPECT_EQ(parse_measured_values(bad).error, ReplyError::CountMismatch);
    bad = t;
    bad.body.erase(bad.body.end() - 6, bad.body.end() - 1);  // five remission bytes lost
    EXPECT_EQ(parse_measured_values(bad).error, ReplyError::CountMismatch);
    EXPECT_THROW(range_and_reflectivity_reply(mm, remission, 100), std::invalid_argument);
}

TEST(Lms2xxTelegram, TheReaderResynchronisesOnWhatALineDoesToBytes) {
    const Bytes a = encode(measured_values_reply({1000, 2000, 3000}));
    const Bytes b = encode({0x80, {0xA0, 0x00, 0x10}});
    Bytes stream{0x55, 0x02, 0x00, 0xFF, 0xFF};  // garbage with an STX and an impossible length
    stream.push_back(kAck);
    stream.insert(stream.end(), a.begin(), a.end());
    Bytes corrupt = a;
    corrupt[6] ^= 0x01;  // one bit flipped in the data: the checksum fails
    stream.insert(stream.end(), corrupt.begin(), corrupt.end());
    Bytes dropped = a;
    dropped.erase(dropped.begin() + 5);  // a byte lost: the length reaches into what follows
    stream.insert(stream.end(), dropped.begin(), dropped.end());
    stream.push_back(kNak);
    stream.insert(stream.end(), b.begin(), b.end());
    stream.insert(stream.end(), a.begin(), a.end());

    // Fed in pieces of random sizes, the reader finds the same as fed at once.
    for (const unsigned seed : {1u, 2u, 3u}) {
        TelegramReader reader;
        std::mt19937 rng(seed);
        std::vector<Received> got;
        for (std::size_t at = 0; at < stream.size();) {
            const std::size_t n = std::min<std::size_t>(1 + rng() % 7, stream.size() - at);
            reader.feed({stream.data() + at, n});
            at += n;
            for (auto& r : read_all(reader)) got.push_back(r);
        }
        // The ACK, a's telegram, then (the corrupt and the cut copy dropped) b and a. (Bytes of
        // a dropped copy may read as an ACK or NAK while the reader looks for the next STX; a
        // driver matches those to its requests by time.)
        using K = Received::Kind;
        ASSERT_FALSE(got.empty());
        EXPECT_EQ(got.front().kind, K::Ack);
        std::vector<Bytes> bodies;
        for (const Received& r : got) {
            if (r.kind == K::Telegram) bodies.push_back(r.telegram.body);
        }
        ASSERT_EQ(bodies.size(), 3u) << "seed " << seed;
        EXPECT_EQ(parse_measured_values({0x80, bodies[0]}).ranges, (std::vector<std::uint16_t>{1000, 2000, 3000}));
        EXPECT_EQ(bodies[1], (Bytes{0xA0, 0x00, 0x10}));
        EXPECT_EQ(bodies[2], bodies[0]);
        EXPECT_GE(reader.dropped().bad_checksums + reader.dropped().bad_lengths, 2u);
        EXPECT_GE(reader.dropped().garbage_bytes, 1u);
        EXPECT_EQ(reader.pending(), 0u);
    }
}

TEST(Lms2xxTelegram, AnIncompleteTelegramWaitsAndAResetForgetsIt) {
    const Bytes a = encode(measured_values_reply({1000}));
    TelegramReader reader;
    reader.feed({a.data(), a.size() - 1});
    EXPECT_FALSE(reader.next());
    EXPECT_EQ(reader.pending(), a.size() - 1);
    reader.reset();
    EXPECT_EQ(reader.pending(), 0u);
    reader.feed(a);
    ASSERT_TRUE(reader.next());
    EXPECT_THROW(encode(Telegram{0, {}}), std::invalid_argument);
    EXPECT_THROW(encode(Telegram{0, Bytes(kMaxBody + 1, 0)}), std::invalid_argument);
}

}  // namespace
}  // namespace nbv::drivers::lms
