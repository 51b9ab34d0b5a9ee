#pragma once
// Numbers in the planners' reasons (text for the log, made at the edge of each decision).
#include <sstream>
#include <string>

namespace nbv {

/// `value` with `digits` decimals, fixed-point.
inline std::string fixed(double value, int digits = 2) {
    std::ostringstream out;
    out.setf(std::ios::fixed);
    out.precision(digits);
    out << value;
    return out.str();
}

}  // namespace nbv
