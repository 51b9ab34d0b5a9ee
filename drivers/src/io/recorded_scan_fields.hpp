#pragma once
// The per-point fields of PCD and PLY files, read where they lie and turned into a
// RecordedScan (x y z required; normals, remission and colors when present).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "parse_support.hpp"

namespace nbv::drivers {

struct Field {
    std::string name;
    int size = 4;       ///< bytes per value
    int count = 1;      ///< values
    char type = 'F';    ///< F float, I signed, U unsigned
    std::size_t offset = 0;  ///< within an interleaved point
};

inline bool field_type_known(const Field& f) {
    if (f.type == 'F') return f.size == 4 || f.size == 8;
    if (f.type == 'I' || f.type == 'U') return f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
    return false;
}

// The fields' values, read where they lie: in the file's bytes (binary, interleaved or field
// by field) or, for text, in a table of doubles filled line by line. No column is copied out
// before the scan is built: for a large binary file those copies and their fresh pages were
// most of the reading time.
class FieldTable {
public:
    FieldTable(std::vector<Field> fields, std::size_t points, std::filesystem::path path,
               std::size_t header_line)
        : fields_(std::move(fields)), n_(points), path_(std::move(path)), header_line_(header_line) {
        for (const Field& f : fields_) {
            point_size_ += static_cast<std::size_t>(f.size) * f.count;
            values_ += f.count;
        }
    }
    std::size_t point_size() const { return point_size_; }
    std::size_t values_per_point() const { return values_; }

    /// One point's values from a text line; the line is kept for errors about that point. The
    /// table grows with the rows read, never ahead of them to the count a header declares (10^8
    /// points declared over one line zero-filled 3.2 GB before the file was found truncated).
    void set_point_values(std::size_t row, const std::vector<double>& values, std::size_t line) {
        const double* before = parsed_.data();
        if (parsed_.size() < (row + 1) * values_) parsed_.resize((row + 1) * values_);
        std::copy(values.begin(), values.end(), parsed_.begin() + static_cast<std::ptrdiff_t>(row * values_));
        if (line > 0) {
            if (lines_.size() <= row) lines_.resize(row + 1, 0);
            lines_[row] = line;
        }
        if (columns_.empty() || parsed_.data() != before) {  // the columns follow the table's memory
            columns_.clear();
            for (std::size_t k = 0; k < values_; ++k) {
                columns_.push_back({reinterpret_cast<const char*>(parsed_.data() + k), values_ * sizeof(double), 'F', 8});
            }
        }
    }
    /// Points one after another, each with all its fields (PCD binary, PLY binary). `data` must
    /// outlive to_scan.
    void set_from_interleaved(const char* data) {
        columns_.clear();
        for (const Field& f : fields_) {
            for (int c = 0; c < f.count; ++c) {
                columns_.push_back({data + f.offset + static_cast<std::size_t>(c) * f.size, point_size_, f.type, f.size});
            }
        }
    }
    /// Each field for all points, one field after another (PCD binary_compressed). `data` must
    /// outlive to_scan.
    void set_from_field_major(const char* data) {
        columns_.clear();
        std::size_t offset = 0;
        for (const Field& f : fields_) {
            const std::size_t stride = static_cast<std::size_t>(f.count) * f.size;
            for (int c = 0; c < f.count; ++c) {
                columns_.push_back({data + offset + static_cast<std::size_t>(c) * f.size, stride, f.type, f.size});
            }
            offset += n_ * stride;
        }
    }

    RecordedScan to_scan(const std::string& name, bool nan_marks_missing) const {
        const int x = column_of({"x"}), y = column_of({"y"}), z = column_of({"z"});
        if (x < 0 || y < 0 || z < 0) throw parse::error_at(path_, header_line_, "no x y z fields");
        const int nx = column_of({"normal_x", "nx"}), ny = column_of({"normal_y", "ny"}),
                  nz = column_of({"normal_z", "nz"});
        const int rem = column_of({"intensity", "remission", "reflectance"});
        const int rgb = column_of({"rgb", "rgba"});
        const int red = column_of({"red", "r"}), green = column_of({"green", "g"}),
                  blue = column_of({"blue", "b"});
        const bool has_normals = nx >= 0 && ny >= 0 && nz >= 0;
        const bool has_colors = rgb >= 0 || (red >= 0 && green >= 0 && blue >= 0);
        double max_remission = 0.0;
        if (rem >= 0) {
            for (std::size_t i = 0; i < n_; ++i) {
                const double v = value(rem, i);
                if (std::isfinite(v)) max_remission = std::max(max_remission, v);
            }
        }
        const double remission_scale = max_remission > 1.0 ? 1.0 / max_remission : 1.0;
        RecordedScan scan;
        scan.name = name;
        scan.points.reserve(n_);
        if (has_normals) scan.normals.reserve(n_);
        if (rem >= 0) scan.remission.reserve(n_);
        if (has_colors) scan.colors.reserve(n_);
        for (std::size_t i = 0; i < n_; ++i) {
            const Eigen::Vector3d p(value(x, i), value(y, i), value(z, i));
            if (!p.allFinite()) {
                if (nan_marks_missing) {
                    ++scan.dropped;
                    continue;
                }
                throw parse::error_at(path_, lines_.empty() ? header_line_ : lines_[i],
                                      "point " + std::to_string(i) + " has a NaN or infinite coordinate");
            }
            scan.points.push_back(p.cast<float>());
            if (has_normals) {
                scan.normals.push_back(Eigen::Vector3d(value(nx, i), value(ny, i), value(nz, i)).cast<float>());
                if (!scan.normals.back().allFinite()) scan.normals.back().setZero();
            }
            if (rem >= 0) {
                const double r = value(rem, i) * remission_scale;
                scan.remission.push_back(std::isfinite(r) ? static_cast<float>(std::clamp(r, 0.0, 1.0)) : 0.0f);
            }
            if (has_colors) scan.colors.push_back(color_at(i, rgb, red, green, blue));
        }
        if (scan.points.empty()) throw parse::error_at(path_, header_line_, "no valid points");
        return scan;
    }

private:
    struct Column {
        const char* first = nullptr;  ///< the first point's value
        std::size_t stride = 0;       ///< bytes from one point's value to the next
        char type = 'F';
        int size = 4;
    };
    template <class T>
    static double load(const char* at) {
        T v;
        std::memcpy(&v, at, sizeof(T));
        return static_cast<double>(v);
    }
    /// The value of column `k` of point `i` (the type's branch is the same for every point).
    double value(int k, std::size_t i) const {
        const Column& c = columns_[static_cast<std::size_t>(k)];
        const char* at = c.first + i * c.stride;
        switch (c.type) {
            case 'F': return c.size == 4 ? load<float>(at) : load<double>(at);
            case 'I':
                if (c.size == 1) return load<std::int8_t>(at);
                if (c.size == 2) return load<std::int16_t>(at);
                if (c.size == 4) return load<std::int32_t>(at);
                return load<std::int64_t>(at);
            default:
                if (c.size == 1) return load<std::uint8_t>(at);
                if (c.size == 2) return load<std::uint16_t>(at);
                if (c.size == 4) return load<std::uint32_t>(at);
                return load<std::uint64_t>(at);
        }
    }
    int column_of(std::initializer_list<const char*> names) const {
        int column = 0;
        for (const Field& f : fields_) {
            for (const char* name : names) {
                if (f.name == name && f.count == 1) return column;
            }
            column += f.count;
        }
        return -1;
    }
    Rgb8 color_at(std::size_t i, int rgb, int red, int green, int blue) const {
        if (rgb >= 0) {  // PCL packs 0x00RRGGBB into the bits of a float (or a 32-bit unsigned)
            const Column& c = columns_[static_cast<std::size_t>(rgb)];
            std::uint32_t bits = 0;
            if (c.size == 4) {
                std::memcpy(&bits, c.first + i * c.stride, 4);
            } else {  // another width: the value itself, where it is one
                const double v = value(rgb, i);
                bits = std::isfinite(v) && v >= 0 && v < 4294967296.0 ? static_cast<std::uint32_t>(v) : 0;
            }
            return {static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8),
                    static_cast<std::uint8_t>(bits)};
        }
        const auto channel = [&](int c) {  // (a NaN is black, as a NaN remission is 0)
            const double v = value(c, i);
            return std::isfinite(v) ? static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0)) : std::uint8_t{0};
        };
        return {channel(red), channel(green), channel(blue)};
    }

    std::vector<Field> fields_;
    std::size_t n_ = 0;
    std::filesystem::path path_;
    std::size_t header_line_ = 0;
    std::size_t point_size_ = 0;
    std::size_t values_ = 0;
    std::vector<Column> columns_;     ///< one per value of a point
    std::vector<double> parsed_;      ///< text files' values, point by point
    std::vector<std::size_t> lines_;
};

}  // namespace nbv::drivers
