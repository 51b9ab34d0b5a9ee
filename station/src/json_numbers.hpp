#pragma once
// Whole numbers from JSON that may come from anywhere: nlohmann's get<int>() of a number such
// as -1.2e10 converts a double beyond int's range, which is undefined behaviour. These take only
// integers (no fraction, no exponent) within the type's range, else std::invalid_argument.
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace nbv::station {

template <typename Int>
Int json_integer(const nlohmann::json& j) {
    static_assert(std::numeric_limits<Int>::is_integer);
    const auto out_of_range = [&] {
        return std::invalid_argument("an integer from " + std::to_string(std::numeric_limits<Int>::min()) + " to " +
                                     std::to_string(std::numeric_limits<Int>::max()) + " expected, not " + j.dump());
    };
    if (j.is_number_unsigned()) {
        const std::uint64_t v = j.get<std::uint64_t>();
        if (v > static_cast<std::uint64_t>(std::numeric_limits<Int>::max())) throw out_of_range();
        return static_cast<Int>(v);
    }
    if (j.is_number_integer()) {
        const std::int64_t v = j.get<std::int64_t>();
        if (v < 0 && !std::numeric_limits<Int>::is_signed) throw out_of_range();
        if (std::numeric_limits<Int>::is_signed && (v < static_cast<std::int64_t>(std::numeric_limits<Int>::min()) ||
                                                     v > static_cast<std::int64_t>(std::numeric_limits<Int>::max()))) {
            throw out_of_range();
        }
        return static_cast<Int>(v);
    }
    throw out_of_range();
}

inline int json_int(const nlohmann::json& j) { return json_integer<int>(j); }

inline std::vector<int> json_ints(const nlohmann::json& j) {
    if (!j.is_array()) throw std::invalid_argument("a list of integers expected");
    std::vector<int> out;
    for (const nlohmann::json& v : j) out.push_back(json_int(v));
    return out;
}

}  // namespace nbv::station
