#pragma once
// The median of a sample, for the robust estimates (noise levels, widths) the engine takes.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace nbv {

/// The element at size / 2 once sorted (the upper median of an even count), in linear time.
/// `values` must not be empty; it is taken by value and reordered.
template <typename T>
T upper_median(std::vector<T> values) {
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
}

}  // namespace nbv
