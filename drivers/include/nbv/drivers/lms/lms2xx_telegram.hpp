#pragma once
// The SICK LMS2xx binary telegram protocol (the LMS200's, over RS-232/RS-422), the bytes only:
// no port, no clock. A telegram is STX (0x02), an address, a 16-bit length (little endian) of
// what follows up to the checksum, the command byte and its data (a reply ends with the unit's
// status byte), and the manual's CRC-16 (little endian) over everything before it. The unit
// answers a request first with one byte, ACK (0x06) or NAK (0x15), then with its reply telegram
// (the command byte with bit 7 set: 0x20 -> 0xA0). Replies come from the unit's address with bit
// 7 set (0x80 for address 0).
//
// TelegramReader takes bytes as they arrive, in any pieces, and gives back telegrams, ACKs and
// NAKs in order; it resynchronises on the next STX after garbage, a wrong checksum or an
// impossible length, and counts what it dropped. The command builders and reply parsers cover
// what the RoSi needs: switching the operating mode (continuous output, values on request, the
// baud rates), the variant (100 or 180 deg at 0.25, 0.5 or 1 deg), and the measured values
// (reply 0xB0: ranges with their flag bits).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace nbv::drivers::lms {

inline constexpr std::uint8_t kStx = 0x02;
inline constexpr std::uint8_t kAck = 0x06;
inline constexpr std::uint8_t kNak = 0x15;
inline constexpr std::uint8_t kReplyBit = 0x80;  ///< of a reply's address and command
/// The longest body (command, data, status) an LMS2xx sends: 0.25 deg over 100 deg is 401
/// values of two bytes, plus counts and status; the manual's limit is 812.
inline constexpr std::size_t kMaxBody = 812;

/// The manual's CRC-16 (generator polynomial 0x8005, as SICK shifts it) over `bytes`.
std::uint16_t crc16(std::span<const std::uint8_t> bytes);

struct Telegram {
    std::uint8_t address = 0;
    std::vector<std::uint8_t> body;  ///< the command byte, its data, and a reply's status byte
    std::uint8_t command() const { return body.empty() ? 0 : body.front(); }
};

/// The bytes of `t`: STX, address, length, body, CRC. Throws std::invalid_argument for an empty
/// body or one longer than kMaxBody.
std::vector<std::uint8_t> encode(const Telegram& t);

/// What the reader found in the stream.
struct Received {
    enum class Kind { Telegram, Ack, Nak };
    Kind kind = Kind::Telegram;
    Telegram telegram;  ///< for Kind::Telegram
};

class TelegramReader {
public:
    /// What was dropped on the way (each count in bytes, except the telegram counts).
    struct Dropped {
        std::size_t garbage_bytes = 0;    ///< bytes outside any telegram (not ACK or NAK)
        std::size_t bad_checksums = 0;    ///< telegrams whose CRC did not match
        std::size_t bad_lengths = 0;      ///< headers with a length of 0 or beyond kMaxBody
    };

    /// Appends bytes as they arrived.
    void feed(std::span<const std::uint8_t> bytes);
    /// The next complete item, in the order it arrived; nullopt until more bytes are fed.
    std::optional<Received> next();
    const Dropped& dropped() const { return dropped_; }
    /// How many bytes were fed before the first one not yet read (after next() gave an item:
    /// the item's last byte is the one before): which of the pieces fed held an item's end.
    std::uint64_t position() const { return erased_ + start_; }
    /// Bytes held for a telegram not complete yet.
    std::size_t pending() const { return buffer_.size() - start_; }
    /// Forgets what is held (a port reopened, a baud rate changed).
    void reset();

private:
    std::vector<std::uint8_t> buffer_;
    std::size_t start_ = 0;  ///< where the unread bytes begin
    std::uint64_t erased_ = 0;  ///< bytes fed and no longer in buffer_
    Dropped dropped_;
};

// ---- Requests (host to unit) ----------------------------------------------------------------

/// The operating modes of command 0x20 the driver uses.
enum class OperatingMode : std::uint8_t {
    Installation = 0x00,       ///< configuration; takes the password
    ContinuousOutput = 0x24,   ///< every scan's values streamed (reply 0xB0 each scan)
    ValuesOnRequest = 0x25,    ///< monitoring, values only on request (0x30)
    Baud38400 = 0x40,
    Baud19200 = 0x41,
    Baud9600 = 0x42,           ///< the unit's rate after power on
    Baud500k = 0x48,
    /// Ranges of every scan and remission over a range of values streamed (reply 0xC4): the
    /// LMS 211 / 221 / 291-S14 ("LMS-FAST") have it, a standard LMS200 refuses it. Takes the
    /// first and last value with remission (stream_range_and_reflectivity).
    RangeAndReflectivity = 0x50,
};
/// The operating mode for a line rate (9600, 19200, 38400 or 500000); nullopt for another.
std::optional<OperatingMode> baud_mode(int baud);
/// The line rate a mode byte switches the unit to; nullopt for a mode that is no rate.
std::optional<int> mode_baud(std::uint8_t mode);
/// A variant the LMS2xx has: 100 or 180 deg at 25, 50 or 100 hundredths of a degree (25 only
/// over 100 deg).
bool valid_variant(int angle_deg, int resolution_cdeg);

/// Command 0x20; the installation mode carries the password (8 characters, "SICK_LMS" by
/// default; std::invalid_argument for another length).
Telegram switch_mode(OperatingMode mode, std::uint8_t address = 0, const std::string& password = "SICK_LMS");
/// Command 0x3B: the scan's width (100 or 180 deg) and its step (25, 50 or 100 hundredths of a
/// degree); std::invalid_argument for another.
Telegram set_variant(int angle_deg, int resolution_cdeg, std::uint8_t address = 0);
/// Command 0x20 with mode 0x50: stream ranges and the remission of values first..last (1-based,
/// first <= last; std::invalid_argument otherwise).
Telegram stream_range_and_reflectivity(std::uint16_t first, std::uint16_t last, std::uint8_t address = 0);
/// Command 0x30 with 0x01: all measured values of the next scan.
Telegram request_values(std::uint8_t address = 0);

// ---- Replies (unit to host) -----------------------------------------------------------------

/// Why a reply could not be read.
enum class ReplyError { None, WrongCommand, TooShort, CountMismatch, Refused };
const char* to_string(ReplyError e);

/// Reply 0xA0 to a mode switch: accepted or not (0x00 is success in its first data byte).
struct ModeReply {
    ReplyError error = ReplyError::None;
    std::uint8_t status = 0;  ///< the unit's status byte
};
ModeReply parse_mode_reply(const Telegram& t);

/// Reply 0xBB to a variant switch: what the unit now runs.
struct VariantReply {
    ReplyError error = ReplyError::None;
    int angle_deg = 0;
    int resolution_cdeg = 0;
    std::uint8_t status = 0;
};
VariantReply parse_variant_reply(const Telegram& t);

/// Reply 0xB0: one scan's measured values. In the 8 m mode (millimetres) a value's low 13 bits
/// are the range and its top three bits flags (field A, field B, dazzle); ranges from
/// kFirstErrorCode up are the unit's codes for no measurement (beyond the range, dazzled, ...).
struct MeasuredValues {
    enum class Unit { Centimetre, Millimetre };
    ReplyError error = ReplyError::None;
    Unit unit = Unit::Millimetre;
    int partial_scan = 0;                 ///< which interlaced partial scan (0-3), 0 for a whole one
    std::vector<std::uint16_t> ranges;    ///< in `unit`, the flag bits removed
    std::vector<std::uint8_t> flags;      ///< bits 13-15 of each value, shifted down
    std::uint8_t status = 0;
    /// Reply 0xC4 only: the remission (0-255) of values reflectivity_first .. + size - 1.
    std::vector<std::uint8_t> reflectivity;
    std::size_t reflectivity_first = 0;  ///< 0-based
    static constexpr std::uint16_t kFirstErrorCode = 0x1FF7;
    static constexpr std::uint16_t kRangeMask = 0x1FFF;
    /// Range i in metres, or nullopt where the unit measured nothing.
    std::optional<double> range_m(std::size_t i) const;
    /// Value i's remission in [0, 1], or nullopt where the reply has none for it.
    std::optional<float> remission(std::size_t i) const;
};
/// Reply 0xB0, or 0xC4 (ranges, then the count, first and last index and one byte each of
/// remission); any other command is WrongCommand.
MeasuredValues parse_measured_values(const Telegram& t);

/// The unit's side (a simulated LMS200): reply 0xB0 for ranges in millimetres (each at most
/// kRangeMask; flags in the top bits), from `address`.
Telegram measured_values_reply(const std::vector<std::uint16_t>& ranges_mm, std::uint8_t status = 0x10,
                               std::uint8_t address = 0, int partial_scan = 0);
/// ... and reply 0xC4: the ranges and the remission of values first .. first + size - 1 (0-based).
Telegram range_and_reflectivity_reply(const std::vector<std::uint16_t>& ranges_mm, const std::vector<std::uint8_t>& reflectivity,
                                      std::size_t first, std::uint8_t status = 0x10, std::uint8_t address = 0);

}  // namespace nbv::drivers::lms
