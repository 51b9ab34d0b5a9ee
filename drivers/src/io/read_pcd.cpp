// PCD v0.7 (PCL's point cloud files): ascii, binary and binary_compressed (LZF) data.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "parse_support.hpp"
#include "recorded_scan_fields.hpp"

namespace nbv::drivers {
namespace {

struct PcdHeader {
    std::vector<Field> fields;
    long width = -1, height = 1, points = -1;
    std::string data;
    std::size_t data_line = 0;     ///< line of DATA
    std::size_t data_offset = 0;   ///< first byte after the DATA line
    Eigen::Isometry3d viewpoint = Eigen::Isometry3d::Identity();
};

PcdHeader parse_header(std::string_view text, const std::filesystem::path& path) {
    PcdHeader h;
    std::vector<std::string> names, sizes, types, counts;
    parse::LineReader reader{text};
    std::size_t& line = reader.line;
    for (std::string l; reader.next(l);) {
        if (l.empty() || l[0] == '#') continue;
        auto words = parse::split_words(l);
        if (words.empty()) continue;
        const std::string key = words[0];
        words.erase(words.begin());
        if (line == 1 && key != "VERSION" && key != "FIELDS") {
            throw parse::error_at(path, line, "not a PCD file (expected a PCD header)");
        }
        if (key == "VERSION") {
        } else if (key == "FIELDS") {
            names = words;
        } else if (key == "SIZE") {
            sizes = words;
        } else if (key == "TYPE") {
            types = words;
        } else if (key == "COUNT") {
            counts = words;
        } else if (key == "WIDTH") {
            h.width = words.size() == 1 ? parse::integer(words[0], path, line) : -1;
        } else if (key == "HEIGHT") {
            h.height = words.size() == 1 ? parse::integer(words[0], path, line) : -1;
        } else if (key == "POINTS") {
            h.points = words.size() == 1 ? parse::integer(words[0], path, line) : -1;
        } else if (key == "VIEWPOINT") {
            if (words.size() != 7) throw parse::error_at(path, line, "VIEWPOINT needs 7 numbers");
            double v[7];
            for (int k = 0; k < 7; ++k) v[k] = parse::number(words[k], path, line);
            h.viewpoint.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
            const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
            if (!(q.norm() > 0.5)) throw parse::error_at(path, line, "VIEWPOINT quaternion is zero");
            h.viewpoint.linear() = q.normalized().toRotationMatrix();
        } else if (key == "DATA") {
            if (words.size() != 1) throw parse::error_at(path, line, "DATA needs one word");
            h.data = words[0];
            h.data_line = line;
            h.data_offset = std::min(reader.pos, text.size());
            break;
        } else {
            throw parse::error_at(path, line, "unknown PCD header key '" + key + "'");
        }
    }
    if (h.data.empty()) throw parse::error_at(path, line, "truncated header: no DATA line");
    if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
        throw parse::error_at(path, h.data_line, "unknown DATA kind '" + h.data + "'");
    }
    if (names.empty() || sizes.size() != names.size() || types.size() != names.size() ||
        (!counts.empty() && counts.size() != names.size())) {
        throw parse::error_at(path, h.data_line, "FIELDS, SIZE, TYPE and COUNT disagree");
    }
    if (h.width < 0 || h.height < 1) throw parse::error_at(path, h.data_line, "bad WIDTH or HEIGHT");
    long product = 0;
    if (__builtin_mul_overflow(h.width, h.height, &product)) {
        throw parse::error_at(path, h.data_line, "WIDTH x HEIGHT overflows");
    }
    if (h.points < 0) h.points = product;
    if (h.points != product) {
        throw parse::error_at(path, h.data_line, "POINTS is not WIDTH x HEIGHT");
    }
    std::size_t offset = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
        Field f;
        f.name = names[i];
        const long size = parse::integer(sizes[i], path, h.data_line);
        const long count = counts.empty() ? 1 : parse::integer(counts[i], path, h.data_line);
        if (size < 1 || size > 8 || count < 1 || count > std::numeric_limits<int>::max()) {
            throw parse::error_at(path, h.data_line, "field '" + names[i] + "': SIZE " + sizes[i] + " or COUNT " +
                                                         (counts.empty() ? "1" : counts[i]) + " out of range");
        }
        f.size = static_cast<int>(size);
        f.count = static_cast<int>(count);
        f.type = types[i].empty() ? '?' : types[i][0];
        f.offset = offset;
        if (!field_type_known(f) || f.count < 1) {
            throw parse::error_at(path, h.data_line, "field '" + f.name + "' has an unknown type");
        }
        offset += static_cast<std::size_t>(f.size) * f.count;
        h.fields.push_back(f);
    }
    return h;
}

// LZF decompression (liblzf's format, as PCL writes it). Every byte of the result is written
// (or the data is refused), so it starts uninitialised.
std::unique_ptr<char[]> lzf_decompress(const unsigned char* in, std::size_t in_size, std::size_t out_size,
                                       const std::filesystem::path& path, std::size_t line) {
    std::unique_ptr<char[]> out(new char[std::max<std::size_t>(out_size, 1)]);
    std::size_t ip = 0, op = 0;
    const auto corrupt = [&] { return parse::error_at(path, line, "corrupt compressed data"); };
    while (ip < in_size) {
        unsigned ctrl = in[ip++];
        if (ctrl < 32) {  // literal run of ctrl + 1 bytes
            const std::size_t n = ctrl + 1;
            if (ip + n > in_size || op + n > out_size) throw corrupt();
            std::memcpy(&out[op], in + ip, n);
            ip += n, op += n;
        } else {  // back reference
            std::size_t len = ctrl >> 5;
            if (len == 7) {
                if (ip >= in_size) throw corrupt();
                len += in[ip++];
            }
            if (ip >= in_size) throw corrupt();
            const std::size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
            len += 2;
            if (back > op || op + len > out_size) throw corrupt();
            if (back >= len) {  // the source does not overlap what is written
                std::memcpy(&out[op], &out[op - back], len);
                op += len;
            } else {  // a repeating run: byte by byte
                for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];
            }
        }
    }
    if (op != out_size) throw corrupt();
    return out;
}

}  // namespace

RecordedScan read_pcd(const std::filesystem::path& path) {
    const parse::FileBytes file(path);
    const std::string_view text = file.view();
    const PcdHeader h = parse_header(text, path);
    const std::size_t n = static_cast<std::size_t>(h.points);
    FieldTable table(h.fields, n, path, h.data_line);
    const std::size_t point_size = table.point_size();
    // Compressed data says its uncompressed size in 32 bits (and must match it, below); binary
    // data is checked against the file's size, text grows with the lines read.
    if (h.data == "binary_compressed" && n > std::numeric_limits<std::uint32_t>::max() / point_size) {
        throw parse::error_at(path, h.data_line, "declares " + std::to_string(n) + " points of " +
                                                     std::to_string(point_size) + " bytes: more than compressed "
                                                     "data can hold (4 GiB)");
    }
    const bool organised = h.height > 1;
    std::unique_ptr<char[]> decompressed;  // binary_compressed: the fields, read by to_scan
    if (h.data == "ascii") {
        parse::LineReader reader{text, h.data_offset, h.data_line};
        const std::size_t& line = reader.line;
        std::size_t row = 0;
        std::vector<double> values;  // (sized by a line that has them: COUNT alone sizes nothing)
        for (std::string l; row < n && reader.next(l);) {
            const auto words = parse::split_words(l);
            if (words.empty()) continue;
            if (words.size() != table.values_per_point()) {
                throw parse::error_at(path, line, "expected " + std::to_string(table.values_per_point()) +
                                                      " values, found " + std::to_string(words.size()));
            }
            values.resize(words.size());
            for (std::size_t k = 0; k < words.size(); ++k) values[k] = parse::number(words[k], path, line);
            table.set_point_values(row++, values, line);
        }
        if (row < n) {
            throw parse::error_at(path, line, "truncated: " + std::to_string(row) + " of " +
                                                  std::to_string(n) + " points");
        }
    } else if (h.data == "binary") {
        const std::size_t available = text.size() - h.data_offset;
        if (n > available / point_size) {  // (n * point_size may not fit in 64 bits)
            throw parse::error_at(path, h.data_line, "truncated binary data: " + std::to_string(available) +
                                                         " bytes, " + std::to_string(n) + " points of " +
                                                         std::to_string(point_size) + " bytes expected");
        }
        table.set_from_interleaved(text.data() + h.data_offset);
    } else {
        if (text.size() - h.data_offset < 8) {
            throw parse::error_at(path, h.data_line, "truncated compressed data");
        }
        std::uint32_t compressed = 0, uncompressed = 0;
        std::memcpy(&compressed, text.data() + h.data_offset, 4);
        std::memcpy(&uncompressed, text.data() + h.data_offset + 4, 4);
        if (uncompressed != n * point_size) {
            throw parse::error_at(path, h.data_line, "compressed data of the wrong size for POINTS");
        }
        if (text.size() - h.data_offset - 8 < compressed) {
            throw parse::error_at(path, h.data_line, "truncated compressed data");
        }
        // LZF expands at most 88 times (a 3-byte reference copies 264 bytes): a larger claim is
        // refused before its buffer is allocated.
        if (uncompressed / 88 > compressed) {
            throw parse::error_at(path, h.data_line, "corrupt compressed data: " + std::to_string(compressed) +
                                                         " bytes cannot hold " + std::to_string(uncompressed));
        }
        decompressed = lzf_decompress(
            reinterpret_cast<const unsigned char*>(text.data() + h.data_offset + 8), compressed,
            uncompressed, path, h.data_line);
        table.set_from_field_major(decompressed.get());
    }
    RecordedScan scan = table.to_scan(path.stem().string(), organised);
    if (!h.viewpoint.isApprox(Eigen::Isometry3d::Identity())) scan.T_map_scan = h.viewpoint;
    return scan;
}

}  // namespace nbv::drivers
