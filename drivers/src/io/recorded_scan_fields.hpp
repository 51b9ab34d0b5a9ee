#pragma once
// The per-point fields of PCD and PLY files, decoded into columns, and turned into a
// RecordedScan (x y z required; normals, remission and colors when present).
#include <cmath>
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

class FieldTable {
public:
    FieldTable(std::vector<Field> fields, std::size_t points, std::filesystem::path path,
               std::size_t header_line)
        : fields_(std::move(fields)), n_(points), path_(std::move(path)), header_line_(header_line) {
        for (const Field& f : fields_) {
            point_size_ += static_cast<std::size_t>(f.size) * f.count;
            values_ += f.count;
        }
        columns_.assign(values_, std::vector<double>(n_));
    }
    std::size_t point_size() const { return point_size_; }
    std::size_t values_per_point() const { return values_; }

    void set_point_values(std::size_t row, const std::vector<double>& values, std::size_t line) {
        for (std::size_t k = 0; k < values_; ++k) columns_[k][row] = values[k];
        if (!lines_.empty() || line > 0) {
            lines_.resize(n_, 0);
            lines_[row] = line;
        }
    }
    /// Points one after another, each with all its fields (PCD binary, PLY binary).
    void set_from_interleaved(const char* data) {
        std::size_t column = 0;
        for (const Field& f : fields_) {
            for (int c = 0; c < f.count; ++c, ++column) {
                decode_column(f, data + f.offset + c * f.size, point_size_, columns_[column]);
            }
        }
    }
    /// Each field for all points, one field after another (PCD binary_compressed).
    void set_from_field_major(const char* data) {
        std::size_t column = 0, offset = 0;
        for (const Field& f : fields_) {
            for (int c = 0; c < f.count; ++c) {
                decode_column(f, data + offset + c * f.size, static_cast<std::size_t>(f.count) * f.size,
                              columns_[column + c]);
            }
            column += f.count;
            offset += n_ * f.count * f.size;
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
            for (double v : columns_[rem]) if (std::isfinite(v)) max_remission = std::max(max_remission, v);
        }
        const double remission_scale = max_remission > 1.0 ? 1.0 / max_remission : 1.0;
        RecordedScan scan;
        scan.name = name;
        scan.points.reserve(n_);
        if (has_normals) scan.normals.reserve(n_);
        if (rem >= 0) scan.remission.reserve(n_);
        if (has_colors) scan.colors.reserve(n_);
        for (std::size_t i = 0; i < n_; ++i) {
            const Eigen::Vector3d p(columns_[x][i], columns_[y][i], columns_[z][i]);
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
                scan.normals.push_back(Eigen::Vector3d(columns_[nx][i], columns_[ny][i], columns_[nz][i])
                                           .cast<float>());
                if (!scan.normals.back().allFinite()) scan.normals.back().setZero();
            }
            if (rem >= 0) {
                const double r = columns_[rem][i] * remission_scale;
                scan.remission.push_back(std::isfinite(r) ? static_cast<float>(std::clamp(r, 0.0, 1.0)) : 0.0f);
            }
            if (has_colors) scan.colors.push_back(color_at(i, rgb, red, green, blue));
        }
        if (scan.points.empty()) throw parse::error_at(path_, header_line_, "no valid points");
        return scan;
    }

private:
    // Values of one field at `first`, `stride` bytes apart; the type is looked at once.
    void decode_column(const Field& f, const char* first, std::size_t stride, std::vector<double>& out) const {
        const auto run = [&](auto tag) {
            using T = decltype(tag);
            for (std::size_t i = 0; i < n_; ++i) {
                T v;
                std::memcpy(&v, first + i * stride, sizeof(T));
                out[i] = static_cast<double>(v);
            }
        };
        switch (f.type) {
            case 'F': f.size == 4 ? run(float{}) : run(double{}); break;
            case 'I':
                if (f.size == 1) run(std::int8_t{});
                else if (f.size == 2) run(std::int16_t{});
                else if (f.size == 4) run(std::int32_t{});
                else run(std::int64_t{});
                break;
            default:
                if (f.size == 1) run(std::uint8_t{});
                else if (f.size == 2) run(std::uint16_t{});
                else if (f.size == 4) run(std::uint32_t{});
                else run(std::uint64_t{});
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
        if (rgb >= 0) {  // PCL packs 0x00RRGGBB into the bits of a float
            const float packed = static_cast<float>(columns_[rgb][i]);
            std::uint32_t bits;
            std::memcpy(&bits, &packed, 4);
            return {static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8),
                    static_cast<std::uint8_t>(bits)};
        }
        const auto channel = [&](int c) {
            return static_cast<std::uint8_t>(std::clamp(columns_[c][i], 0.0, 255.0));
        };
        return {channel(red), channel(green), channel(blue)};
    }

    std::vector<Field> fields_;
    std::size_t n_ = 0;
    std::filesystem::path path_;
    std::size_t header_line_ = 0;
    std::size_t point_size_ = 0;
    std::size_t values_ = 0;
    std::vector<std::vector<double>> columns_;
    std::vector<std::size_t> lines_;
};

}  // namespace nbv::drivers
