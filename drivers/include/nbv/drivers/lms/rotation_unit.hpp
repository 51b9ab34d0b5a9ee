#pragma once
// The rotation unit's angle over time, from the text lines it sends on its own serial line.
// Two kinds, behind one interface:
//   - an encoder: "A <ticks> <micros>" lines, the encoder's count (modulo ticks_per_turn) and
//     the unit's microsecond clock (32 bits, wrapping every 71.6 min) when it was read;
//   - a constant-speed unit with an index: "I <micros>" at each index pulse (the zero angle),
//     the angle in between by the time since the last pulse over the turn's period.
// Both unwrap the counts and the clock and give the axis angle at any time between the first
// and the last report by linear interpolation (for a RoSi line's time stamp: the assembly of
// lines into a depth image interpolates the unit's angle at each line's time). Lines are read
// strictly: a malformed one is refused with its words and changes nothing. Pure: no port.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nbv::drivers {

class RotationAngles {
public:
    virtual ~RotationAngles() = default;
    /// Takes one line from the unit (without its newline); false with `why` for a line it
    /// cannot read (it is then ignored).
    virtual bool take(std::string_view line, std::string& why) = 0;
    /// The axis angle [rad, unwrapped: it grows past 2 pi] at t_s (the unit's clock in
    /// seconds, unwrapped), nullopt outside what the unit reported.
    virtual std::optional<double> angle_rad(double t_s) const = 0;
    /// The unit's (unwrapped) time of the last report taken, nullopt before the first: what the
    /// host's clock is matched against when the report arrives.
    virtual std::optional<double> last_time_s() const = 0;
};

/// "A <ticks> <micros>".
class EncoderAngles : public RotationAngles {
public:
    /// ticks_per_turn > 0 (std::invalid_argument otherwise).
    explicit EncoderAngles(std::uint32_t ticks_per_turn);
    bool take(std::string_view line, std::string& why) override;
    std::optional<double> angle_rad(double t_s) const override;
    std::optional<double> last_time_s() const override;
    std::size_t samples() const { return t_s_.size(); }

private:
    std::uint32_t ticks_per_turn_;
    std::vector<double> t_s_, angle_rad_;  ///< unwrapped, in time order
    std::uint32_t last_ticks_ = 0, last_micros_ = 0;
    double turns_ = 0.0, clock_wraps_s_ = 0.0;
};

/// "I <micros>" at each index pulse of a unit turning at a constant speed.
class IndexedAngles : public RotationAngles {
public:
    bool take(std::string_view line, std::string& why) override;
    std::optional<double> angle_rad(double t_s) const override;
    std::optional<double> last_time_s() const override;
    std::size_t pulses() const { return t_s_.size(); }

private:
    std::vector<double> t_s_;  ///< the pulses, unwrapped
    std::uint32_t last_micros_ = 0;
    double clock_wraps_s_ = 0.0;
};

}  // namespace nbv::drivers
