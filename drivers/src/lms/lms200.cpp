#include "nbv/drivers/lms/lms200.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace nbv::drivers {
namespace {

using clock = std::chrono::steady_clock;

/// A line's values: its width over its step, both ends included (361 at 180 deg and 0.5 deg).
int line_values(const Lms200Config& c) { return c.angle_deg * 100 / c.resolution_cdeg + 1; }

Lms200Config checked(Lms200Config c) {
    if (!lms::baud_mode(c.baud)) {
        throw std::invalid_argument("LMS200: baud " + std::to_string(c.baud) + " (9600, 19200, 38400 or 500000)");
    }
    lms::set_variant(c.angle_deg, c.resolution_cdeg);  // throws for a variant the unit has not
    // A 0xC4 telegram holds 2 bytes of range and 1 of remission a value, and 10 more.
    const int values = line_values(c);
    if (c.reflectivity && 3 * values + 10 > static_cast<int>(lms::kMaxBody)) {
        throw std::invalid_argument("LMS200: remission over a line of " + std::to_string(values) +
                                    " values does not fit a telegram (at most " + std::to_string((lms::kMaxBody - 10) / 3) +
                                    "): use 1 deg steps or the 100 deg variant at 0.5 deg");
    }
    if (!(c.answer_timeout_s > 0) || c.retries < 0) {
        throw std::invalid_argument("LMS200: answer_timeout_s must be > 0 and retries >= 0");
    }
    return c;
}

clock::time_point after(double seconds) {
    return clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(std::max(0.0, seconds)));
}

std::string hex(std::uint8_t b) {
    static const char* digits = "0123456789ABCDEF";
    return std::string("0x") + digits[b >> 4] + digits[b & 0x0F];
}

}  // namespace

Lms200::Lms200(Lms200Config config) : config_(checked(std::move(config))), port_(config_.port, 9600) {}

DeviceStatus Lms200::receive(lms::Received& item, clock::time_point deadline) {
    std::vector<std::uint8_t> bytes;
    for (;;) {
        if (auto r = reader_.next()) {
            item = std::move(*r);
            // Its last byte came in the first piece that reaches past it.
            while (pieces_.size() > 1 && pieces_.front().first < reader_.position()) pieces_.pop_front();
            arrived_ = pieces_.empty() ? clock::now() : pieces_.front().second;
            return DeviceStatus::Ok;
        }
        const double left = std::chrono::duration<double>(deadline - clock::now()).count();
        if (left <= 0) return DeviceStatus::Timeout;
        bytes.clear();
        const DeviceStatus s = port_.read_some(bytes, left);
        if (s == DeviceStatus::DeviceLost) return s;
        if (s == DeviceStatus::Ok) {
            reader_.feed(bytes);
            fed_ += bytes.size();
            pieces_.push_back({fed_, clock::now()});
        }
    }
}

LmsAnswer Lms200::ask(const lms::Telegram& request, lms::Telegram& reply) {
    const std::vector<std::uint8_t> bytes = lms::encode(request);
    const std::uint8_t want = static_cast<std::uint8_t>(request.command() | lms::kReplyBit);
    const LmsAnswer lost{DeviceStatus::DeviceLost, false, "the line to the LMS200 (" + port_.path() + ") is gone"};
    LmsAnswer answer;
    for (int attempt = 0; attempt <= config_.retries; ++attempt) {
        port_.discard_input();
        reader_.reset(), pieces_.clear();
        if (port_.write(bytes, config_.answer_timeout_s) == DeviceStatus::DeviceLost) return lost;
        const clock::time_point deadline = after(config_.answer_timeout_s);
        bool acked = false, nak = false;
        for (;;) {
            lms::Received item;
            const DeviceStatus s = receive(item, deadline);
            if (s == DeviceStatus::DeviceLost) return lost;
            if (s != DeviceStatus::Ok) break;
            if (item.kind == lms::Received::Kind::Ack) {
                acked = true;
            } else if (item.kind == lms::Received::Kind::Nak) {
                nak = true;
                break;
            } else if (item.telegram.command() == want) {
                reply = std::move(item.telegram);  // (an ACK lost on the line does not matter)
                return {};
            }  // else: a streamed scan or a stale reply, skipped
        }
        answer.status = DeviceStatus::Timeout;
        answer.why = "command " + hex(request.command()) + ": " +
                     (nak ? "the LMS200 answered NAK" : acked ? "no reply after the ACK" : "no answer") + " after " +
                     std::to_string(attempt + 1) + " tries at " + std::to_string(port_.baud()) + " baud";
    }
    return answer;
}

LmsAnswer Lms200::switch_to(const lms::Telegram& request, const char* what) {
    lms::Telegram reply;
    LmsAnswer a = ask(request, reply);
    if (!a.ok()) return a;
    const lms::ModeReply r = lms::parse_mode_reply(reply);
    if (r.error != lms::ReplyError::None) {
        return {DeviceStatus::Ok, true, std::string("the LMS200 did not switch to ") + what + ": " + lms::to_string(r.error)};
    }
    return a;
}

LmsAnswer Lms200::start() {
    const lms::OperatingMode rate = *lms::baud_mode(config_.baud);
    const std::string rate_words = std::to_string(config_.baud) + " baud";
    if (port_.baud() != config_.baud) {
        LmsAnswer a = switch_to(lms::switch_mode(rate), rate_words.c_str());
        if (a.status == DeviceStatus::Timeout) {
            // No answer at 9600: an earlier session may have left the unit at the rate asked for.
            port_.set_baud(config_.baud);
            reader_.reset(), pieces_.clear();
            a = switch_to(lms::switch_mode(rate), rate_words.c_str());
            if (!a.ok()) {
                a.why = "no answer at 9600 baud nor at " + rate_words + " (" + a.why + ")";
                return a;
            }
        } else if (!a.ok()) {
            return a;
        }
        port_.set_baud(config_.baud);
    }
    lms::Telegram reply;
    LmsAnswer a = ask(lms::set_variant(config_.angle_deg, config_.resolution_cdeg), reply);
    if (!a.ok()) return a;
    const lms::VariantReply v = lms::parse_variant_reply(reply);
    if (v.error != lms::ReplyError::None || v.angle_deg != config_.angle_deg ||
        v.resolution_cdeg != config_.resolution_cdeg) {
        std::ostringstream why;
        why << "the LMS200 did not take the variant " << config_.angle_deg << " deg at " << config_.resolution_cdeg / 100.0
            << " deg (it answered " << lms::to_string(v.error) << ", " << v.angle_deg << " deg at "
            << v.resolution_cdeg / 100.0 << " deg)";
        return {DeviceStatus::Ok, true, why.str()};
    }
    if (!config_.reflectivity) return switch_to(lms::switch_mode(lms::OperatingMode::ContinuousOutput), "continuous output");
    return switch_to(lms::stream_range_and_reflectivity(1, static_cast<std::uint16_t>(line_values(config_))),
                     "ranges with remission (mode 0x50: only the LMS 211 / 221 / 291-S14 have it)");
}

void Lms200::discard_pending() {
    port_.discard_input();
    reader_.reset();
    pieces_.clear();
    fed_ = reader_.position();
}

LmsAnswer Lms200::stop() { return switch_to(lms::switch_mode(lms::OperatingMode::ValuesOnRequest), "values on request"); }

DeviceStatus Lms200::next_line(ScanLine& line, double timeout_s) {
    const clock::time_point deadline = after(timeout_s);
    for (;;) {
        lms::Received item;
        const DeviceStatus s = receive(item, deadline);
        if (s != DeviceStatus::Ok) return s;
        if (item.kind != lms::Received::Kind::Telegram) continue;
        if (item.telegram.command() != 0xB0 && item.telegram.command() != 0xC4) continue;
        const lms::MeasuredValues m = lms::parse_measured_values(item.telegram);
        if (m.error != lms::ReplyError::None) continue;
        line.received = arrived_;
        line.bytes = item.telegram.body.size() + 6;  // STX, address, length, the body, CRC
        line.partial_scan = m.partial_scan;
        line.flags = m.flags;
        line.ranges_m.resize(m.ranges.size());
        for (std::size_t i = 0; i < m.ranges.size(); ++i) line.ranges_m[i] = m.range_m(i);
        line.remission.clear();
        if (!m.reflectivity.empty()) {
            line.remission.resize(m.ranges.size());
            for (std::size_t i = 0; i < m.ranges.size(); ++i) {
                line.remission[i] = m.remission(i).value_or(std::numeric_limits<float>::quiet_NaN());
            }
        }
        return DeviceStatus::Ok;
    }
}

}  // namespace nbv::drivers
