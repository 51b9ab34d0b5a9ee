#include "nbv/drivers/lms/lms2xx_telegram.hpp"

#include <algorithm>
#include <stdexcept>

namespace nbv::drivers::lms {
namespace {

constexpr std::size_t kHeader = 4;   // STX, address, length
constexpr std::size_t kTrailer = 2;  // CRC

std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
    out.push_back(static_cast<std::uint8_t>(v & 0xFF));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
}

/// A reply's data (after the command byte, before the status byte), or nullopt where `t` is not
/// reply `command` with at least `least` data bytes.
std::optional<std::span<const std::uint8_t>> reply_data(const Telegram& t, std::uint8_t command, std::size_t least,
                                                        ReplyError& error) {
    if (t.command() != command) {
        error = ReplyError::WrongCommand;
        return std::nullopt;
    }
    if (t.body.size() < 2 + least) {
        error = ReplyError::TooShort;
        return std::nullopt;
    }
    return std::span<const std::uint8_t>(t.body).subspan(1, t.body.size() - 2);
}

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes) {
    // The LMS manual's shift register: each byte enters paired with the one before it.
    std::uint16_t crc = 0;
    std::uint8_t previous = 0;
    for (const std::uint8_t b : bytes) {
        crc = (crc & 0x8000) ? static_cast<std::uint16_t>(((crc & 0x7FFF) << 1) ^ 0x8005)
                             : static_cast<std::uint16_t>(crc << 1);
        crc ^= static_cast<std::uint16_t>(b | (previous << 8));
        previous = b;
    }
    return crc;
}

std::vector<std::uint8_t> encode(const Telegram& t) {
    if (t.body.empty() || t.body.size() > kMaxBody) {
        throw std::invalid_argument("LMS telegram: a body of " + std::to_string(t.body.size()) +
                                    " bytes (1 to " + std::to_string(kMaxBody) + ")");
    }
    const std::size_t n = t.body.size();
    std::vector<std::uint8_t> out(kHeader + n + kTrailer);
    out[0] = kStx;
    out[1] = t.address;
    out[2] = static_cast<std::uint8_t>(n & 0xFF);
    out[3] = static_cast<std::uint8_t>(n >> 8);
    std::copy(t.body.begin(), t.body.end(), out.begin() + kHeader);
    const std::uint16_t crc = crc16({out.data(), kHeader + n});
    out[kHeader + n] = static_cast<std::uint8_t>(crc & 0xFF);
    out[kHeader + n + 1] = static_cast<std::uint8_t>(crc >> 8);
    return out;
}

void TelegramReader::feed(std::span<const std::uint8_t> bytes) {
    if (start_ > 0 && start_ >= buffer_.size() / 2) {  // keep the buffer from growing
        buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
        erased_ += start_;
        start_ = 0;
    }
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Received> TelegramReader::next() {
    while (start_ < buffer_.size()) {
        const std::uint8_t first = buffer_[start_];
        if (first == kAck || first == kNak) {
            ++start_;
            Received r;
            r.kind = first == kAck ? Received::Kind::Ack : Received::Kind::Nak;
            return r;
        }
        if (first != kStx) {
            ++start_;
            ++dropped_.garbage_bytes;
            continue;
        }
        if (buffer_.size() - start_ < kHeader) return std::nullopt;
        const std::size_t length = u16(&buffer_[start_ + 2]);
        if (length == 0 || length > kMaxBody) {
            // Not a header: this STX was a data byte (or noise); look again from the next byte.
            ++dropped_.bad_lengths;
            ++start_;
            continue;
        }
        const std::size_t total = kHeader + length + kTrailer;
        if (buffer_.size() - start_ < total) return std::nullopt;
        const std::uint8_t* p = &buffer_[start_];
        const std::uint16_t sent = u16(p + kHeader + length);
        if (crc16({p, kHeader + length}) != sent) {
            ++dropped_.bad_checksums;
            ++start_;  // a telegram may begin inside the rejected bytes
            continue;
        }
        Received r;
        r.telegram.address = p[1];
        r.telegram.body.assign(p + kHeader, p + kHeader + length);
        start_ += total;
        return r;
    }
    return std::nullopt;
}

void TelegramReader::reset() {
    erased_ += buffer_.size();
    buffer_.clear();
    start_ = 0;
}

namespace {

struct BaudMode {
    int baud;
    OperatingMode mode;
};
constexpr BaudMode kBaudModes[] = {{9600, OperatingMode::Baud9600},
                                   {19200, OperatingMode::Baud19200},
                                   {38400, OperatingMode::Baud38400},
                                   {500000, OperatingMode::Baud500k}};

}  // namespace

std::optional<OperatingMode> baud_mode(int baud) {
    for (const BaudMode& b : kBaudModes) {
        if (b.baud == baud) return b.mode;
    }
    return std::nullopt;
}

std::optional<int> mode_baud(std::uint8_t mode) {
    for (const BaudMode& b : kBaudModes) {
        if (static_cast<std::uint8_t>(b.mode) == mode) return b.baud;
    }
    return std::nullopt;
}

bool valid_variant(int angle_deg, int resolution_cdeg) {
    return (angle_deg == 100 || angle_deg == 180) &&
           (resolution_cdeg == 25 || resolution_cdeg == 50 || resolution_cdeg == 100) &&
           !(angle_deg == 180 && resolution_cdeg == 25);
}

Telegram switch_mode(OperatingMode mode, std::uint8_t address, const std::string& password) {
    Telegram t;
    t.address = address;
    t.body.reserve(10);
    t.body.push_back(0x20);
    t.body.push_back(static_cast<std::uint8_t>(mode));
    if (mode == OperatingMode::Installation) {
        if (password.size() != 8) throw std::invalid_argument("LMS installation mode: the password has 8 characters");
        for (const char c : password) t.body.push_back(static_cast<std::uint8_t>(c));
    }
    return t;
}

Telegram set_variant(int angle_deg, int resolution_cdeg, std::uint8_t address) {
    if (!valid_variant(angle_deg, resolution_cdeg)) {
        if (angle_deg == 180 && resolution_cdeg == 25) {
            throw std::invalid_argument("LMS variant: 0.25 deg steps only over 100 deg");
        }
        throw std::invalid_argument("LMS variant: " + std::to_string(angle_deg) + " deg at " +
                                    std::to_string(resolution_cdeg) +
                                    " hundredths (100 or 180 deg; 25, 50 or 100 hundredths)");
    }
    Telegram t{address, {0x3B}};
    put_u16(t.body, static_cast<std::uint16_t>(angle_deg));
    put_u16(t.body, static_cast<std::uint16_t>(resolution_cdeg));
    return t;
}

Telegram request_values(std::uint8_t address) { return {address, {0x30, 0x01}}; }

Telegram stream_range_and_reflectivity(std::uint16_t first, std::uint16_t last, std::uint8_t address) {
    if (first < 1 || last < first || last > 1023) {
        throw std::invalid_argument("LMS range and reflectivity: values 1 <= first <= last <= 1023");
    }
    Telegram t{address, {0x20, static_cast<std::uint8_t>(OperatingMode::RangeAndReflectivity)}};
    put_u16(t.body, first);
    put_u16(t.body, last);
    return t;
}

const char* to_string(ReplyError e) {
    switch (e) {
        case ReplyError::None: return "none";
        case ReplyError::WrongCommand: return "another reply than expected";
        case ReplyError::TooShort: return "a reply too short for its contents";
        case ReplyError::CountMismatch: return "a value count that does not fit the reply's length";
        case ReplyError::Refused: return "the unit refused the request";
    }
    return "?";
}

ModeReply parse_mode_reply(const Telegram& t) {
    ModeReply r;
    const auto data = reply_data(t, 0xA0, 1, r.error);
    if (!data) return r;
    r.status = t.body.back();
    if ((*data)[0] != 0x00) r.error = ReplyError::Refused;
    return r;
}

VariantReply parse_variant_reply(const Telegram& t) {
    VariantReply r;
    const auto data = reply_data(t, 0xBB, 5, r.error);
    if (!data) return r;
    r.status = t.body.back();
    r.angle_deg = u16(data->data() + 1);
    r.resolution_cdeg = u16(data->data() + 3);
    if ((*data)[0] != 0x01) r.error = ReplyError::Refused;
    return r;
}

std::optional<double> MeasuredValues::range_m(std::size_t i) const {
    const std::uint16_t v = ranges.at(i);
    if (v >= kFirstErrorCode) return std::nullopt;
    return v * (unit == Unit::Millimetre ? 0.001 : 0.01);
}

std::optional<float> MeasuredValues::remission(std::size_t i) const {
    if (i < reflectivity_first || i >= reflectivity_first + reflectivity.size()) return std::nullopt;
    return reflectivity[i - reflectivity_first] / 255.0f;
}

namespace {

/// The count word and the values after it (0xB0's and 0xC4's first block); false where the
/// data hold fewer than its count says.
bool read_ranges(std::span<const std::uint8_t> data, MeasuredValues& m) {
    const std::uint8_t* p = data.data();
    const std::size_t count = p[0] | ((p[1] & 0x03) << 8);
    m.partial_scan = (p[1] >> 3) & 0x03;
    m.unit = ((p[1] >> 6) & 0x03) == 0x01 ? MeasuredValues::Unit::Millimetre : MeasuredValues::Unit::Centimetre;
    if (data.size() - 2 < 2 * count) return false;
    m.ranges.resize(count);
    m.flags.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint16_t v = u16(p + 2 + 2 * i);
        m.ranges[i] = v & MeasuredValues::kRangeMask;
        m.flags[i] = static_cast<std::uint8_t>(v >> 13);
    }
    return true;
}

/// 0xC4's second block: count, first and last index (1-based), one byte a value.
bool read_reflectivity(std::span<const std::uint8_t> rest, MeasuredValues& m) {
    if (rest.size() < 6) return false;
    const std::size_t count = rest[0] | ((rest[1] & 0x03) << 8);
    const std::size_t first = u16(&rest[2]), last = u16(&rest[4]);
    // The values themselves, and at most one byte more (a real-time scan index).
    if (first < 1 || last < first || last - first + 1 != count || last > m.ranges.size()) return false;
    if (rest.size() - 6 < count || rest.size() - 6 > count + 1) return false;
    m.reflectivity.assign(rest.begin() + 6, rest.begin() + 6 + static_cast<std::ptrdiff_t>(count));
    m.reflectivity_first = first - 1;
    return true;
}

}  // namespace

MeasuredValues parse_measured_values(const Telegram& t) {
    MeasuredValues m;
    const bool with_remission = t.command() == 0xC4;
    const auto data = reply_data(t, with_remission ? 0xC4 : 0xB0, 2, m.error);
    if (!data) return m;
    m.status = t.body.back();
    bool ok = read_ranges(*data, m);
    const std::size_t after = 2 + 2 * m.ranges.size();
    if (ok && with_remission) {
        ok = read_reflectivity(data->subspan(after), m);
    } else if (ok) {
        ok = data->size() - after <= 1;  // at most a real-time scan index
    }
    if (!ok) {
        m = MeasuredValues{};
        m.error = ReplyError::CountMismatch;
    }
    return m;
}

Telegram measured_values_reply(const std::vector<std::uint16_t>& ranges_mm, std::uint8_t status, std::uint8_t address,
                               int partial_scan) {
    if (ranges_mm.size() > 1023 || partial_scan < 0 || partial_scan > 3) {
        throw std::invalid_argument("LMS measured values: at most 1023 values and partial scans 0-3");
    }
    Telegram t{static_cast<std::uint8_t>(address | kReplyBit), {0xB0}};
    const std::size_t n = ranges_mm.size();
    t.body.push_back(static_cast<std::uint8_t>(n & 0xFF));
    t.body.push_back(static_cast<std::uint8_t>(((n >> 8) & 0x03) | (partial_scan << 3) | (0x01 << 6)));
    for (const std::uint16_t v : ranges_mm) put_u16(t.body, v);
    t.body.push_back(status);
    return t;
}

Telegram range_and_reflectivity_reply(const std::vector<std::uint16_t>& ranges_mm, const std::vector<std::uint8_t>& reflectivity,
                                      std::size_t first, std::uint8_t status, std::uint8_t address) {
    if (reflectivity.empty() || first + reflectivity.size() > ranges_mm.size()) {
        throw std::invalid_argument("LMS range and reflectivity: remission for values within the line");
    }
    Telegram t = measured_values_reply(ranges_mm, status, address);
    t.body.front() = 0xC4;
    t.body.pop_back();  // the status goes last
    const std::size_t n = reflectivity.size();
    t.body.push_back(static_cast<std::uint8_t>(n & 0xFF));
    t.body.push_back(static_cast<std::uint8_t>((n >> 8) & 0x03));
    put_u16(t.body, static_cast<std::uint16_t>(first + 1));
    put_u16(t.body, static_cast<std::uint16_t>(first + n));
    t.body.insert(t.body.end(), reflectivity.begin(), reflectivity.end());
    t.body.push_back(status);
    return t;
}

}  // namespace nbv::drivers::lms
