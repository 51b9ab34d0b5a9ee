// PLY point clouds and meshes: the vertex element and the faces after it (ascii or binary
// little endian).
#include <algorithm>
#include <cstring>

#include "nbv/drivers/io/recorded_scans.hpp"
#include "parse_support.hpp"
#include "recorded_scan_fields.hpp"

namespace nbv::drivers {
namespace {

struct PlyElement {
    std::string name;
    std::size_t count = 0;
    std::vector<Field> properties;
    bool has_list = false;
    Field list_count, list_index;  ///< the list's types (one list per element is read: faces)
    std::size_t line = 0;
};

bool ply_type(const std::string& name, Field& f) {
    static const std::pair<const char*, std::pair<int, char>> types[] = {
        {"char", {1, 'I'}},   {"int8", {1, 'I'}},    {"uchar", {1, 'U'}},   {"uint8", {1, 'U'}},
        {"short", {2, 'I'}},  {"int16", {2, 'I'}},   {"ushort", {2, 'U'}},  {"uint16", {2, 'U'}},
        {"int", {4, 'I'}},    {"int32", {4, 'I'}},   {"uint", {4, 'U'}},    {"uint32", {4, 'U'}},
        {"float", {4, 'F'}},  {"float32", {4, 'F'}}, {"double", {8, 'F'}},  {"float64", {8, 'F'}}};
    for (const auto& [n, t] : types) {
        if (name == n) {
            f.size = t.first, f.type = t.second;
            return true;
        }
    }
    return false;
}

std::uint64_t read_unsigned(const char* p, const Field& f) {
    std::uint64_t v = 0;
    std::memcpy(&v, p, static_cast<std::size_t>(f.size));  // little endian
    if (f.type == 'I' && f.size < 8 && (v >> (8 * f.size - 1)) & 1) return ~std::uint64_t{0};  // negative
    return v;
}

// Appends the fan of one polygon, checking its indices.
void add_polygon(const std::vector<std::uint64_t>& corners, std::size_t vertices, std::vector<Eigen::Vector3i>& out,
                 const std::filesystem::path& path, std::size_t line, std::size_t face) {
    for (std::uint64_t c : corners) {
        if (c >= vertices) {
            throw parse::error_at(path, line, "face " + std::to_string(face) + " names vertex " +
                                                  std::to_string(static_cast<long long>(c)) + " of " +
                                                  std::to_string(vertices));
        }
    }
    for (std::size_t k = 2; k < corners.size(); ++k) {
        out.emplace_back(static_cast<int>(corners[0]), static_cast<int>(corners[k - 1]), static_cast<int>(corners[k]));
    }
}

std::vector<Eigen::Vector3i> read_binary_faces(std::string_view text, std::size_t offset, const PlyElement& face,
                                               std::size_t vertices, const std::filesystem::path& path) {
    // Each face holds its count at least.
    parse::check_count(face.count, face.list_count.size, text.size() - std::min(offset, text.size()), path, face.line,
                       "faces");
    std::vector<Eigen::Vector3i> out;
    out.reserve(face.count);
    std::vector<std::uint64_t> corners;
    for (std::size_t i = 0; i < face.count; ++i) {
        if (offset + face.list_count.size > text.size()) {
            throw parse::error_at(path, face.line, "truncated binary data: face " + std::to_string(i) + " of " +
                                                       std::to_string(face.count));
        }
        const std::uint64_t n = read_unsigned(text.data() + offset, face.list_count);
        offset += face.list_count.size;
        if (n > 64 || offset + n * face.list_index.size > text.size()) {
            throw parse::error_at(path, face.line, "truncated or corrupt face " + std::to_string(i));
        }
        corners.resize(n);
        for (std::size_t k = 0; k < n; ++k, offset += face.list_index.size) {
            corners[k] = read_unsigned(text.data() + offset, face.list_index);
        }
        add_polygon(corners, vertices, out, path, face.line, i);
    }
    return out;
}

std::vector<Eigen::Vector3i> read_ascii_faces(std::string_view text, std::size_t data_offset, std::size_t header_lines,
                                              std::size_t skip_lines,
                                              const PlyElement& face, std::size_t vertices,
                                              const std::filesystem::path& path) {
    std::vector<Eigen::Vector3i> out;
    parse::LineReader data{text, data_offset, header_lines};
    std::size_t skipped = 0, row = 0;
    std::vector<std::uint64_t> corners;
    for (std::string l; row < face.count && data.next(l);) {
        const auto w = parse::split_words(l);
        if (w.empty()) continue;
        if (skipped < skip_lines) {
            ++skipped;
            continue;
        }
        const long n = parse::integer(w[0], path, data.line);
        if (n < 0 || static_cast<std::size_t>(n) + 1 != w.size()) {
            throw parse::error_at(path, data.line, "face " + std::to_string(row) + ": the count does not match its indices");
        }
        corners.clear();
        for (std::size_t k = 1; k < w.size(); ++k) {
            const long c = parse::integer(w[k], path, data.line);
            corners.push_back(c < 0 ? ~std::uint64_t{0} : static_cast<std::uint64_t>(c));
        }
        add_polygon(corners, vertices, out, path, data.line, row++);
    }
    if (row < face.count) {
        throw parse::error_at(path, face.line, "truncated: " + std::to_string(row) + " of " + std::to_string(face.count) + " faces");
    }
    return out;
}

}  // namespace

RecordedScan read_ply(const std::filesystem::path& path) {
    const parse::FileBytes file(path);
    const std::string_view text = file.view();
    std::vector<PlyElement> elements;
    std::string format;
    std::size_t data_offset = std::string::npos;
    parse::LineReader reader{text};
    std::size_t& line = reader.line;
    for (std::string l; reader.next(l);) {
        const auto w = parse::split_words(l);
        if (line == 1) {
            if (w.size() != 1 || w[0] != "ply") throw parse::error_at(path, 1, "not a PLY file (no 'ply' line)");
            continue;
        }
        if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "format") {
            if (w.size() != 3) throw parse::error_at(path, line, "bad format line");
            format = w[1];
            if (format != "ascii" && format != "binary_little_endian") {
                throw parse::error_at(path, line, "unsupported PLY format '" + format + "'");
            }
        } else if (w[0] == "element") {
            if (w.size() != 3) throw parse::error_at(path, line, "bad element line");
            const long count = parse::integer(w[2], path, line);
            if (count < 0) throw parse::error_at(path, line, "negative element count");
            elements.push_back({w[1], static_cast<std::size_t>(count), {}, false, {}, {}, line});
        } else if (w[0] == "property") {
            if (elements.empty()) throw parse::error_at(path, line, "property before any element");
            PlyElement& e = elements.back();
            if (w.size() >= 2 && w[1] == "list") {
                e.has_list = true;
                if (w.size() != 5 || !ply_type(w[2], e.list_count) || !ply_type(w[3], e.list_index) ||
                    e.list_count.type == 'F' || e.list_index.type == 'F') {
                    throw parse::error_at(path, line, "bad list property line");
                }
                e.list_index.name = w[4];
                continue;
            }
            Field f;
            if (w.size() != 3 || !ply_type(w[1], f)) {
                throw parse::error_at(path, line, "bad property line");
            }
            f.name = w[2];
            f.offset = e.properties.empty()
                           ? 0
                           : e.properties.back().offset + e.properties.back().size;
            e.properties.push_back(f);
        } else if (w[0] == "end_header") {
            data_offset = std::min(reader.pos, text.size());
            break;
        } else {
            throw parse::error_at(path, line, "unknown PLY header line '" + w[0] + "'");
        }
    }
    if (data_offset == std::string::npos) throw parse::error_at(path, line, "truncated header: no end_header");
    if (format.empty()) throw parse::error_at(path, line, "no format line");
    const std::size_t header_lines = line;

    // Elements before the vertices are skipped; they must have fixed-size records.
    std::size_t skip_bytes = 0, skip_lines = 0;
    const PlyElement* vertex = nullptr;
    for (const PlyElement& e : elements) {
        if (e.name == "vertex") {
            vertex = &e;
            break;
        }
        if (e.has_list && format != "ascii") {
            throw parse::error_at(path, e.line, "unsupported: a list element before the vertices");
        }
        std::size_t record = 0;
        for (const Field& f : e.properties) record += f.size;
        if (format != "ascii") {  // (text is skipped line by line)
            parse::check_count(e.count, record, text.size() - data_offset - skip_bytes, path, e.line, e.name + " records");
            skip_bytes += record * e.count;
        }
        skip_lines += e.count;
    }
    if (!vertex) throw parse::error_at(path, header_lines, "no vertex element");
    if (vertex->has_list) throw parse::error_at(path, vertex->line, "vertex element with a list property");
    FieldTable table(vertex->properties, vertex->count, path, vertex->line);
    if (format == "ascii") {  // (the table grows with the lines read)
        std::size_t row = 0, skipped = 0;
        parse::LineReader data{text, data_offset, header_lines};
        line = header_lines;
        std::vector<double> values;  // (sized by a line that has them)
        for (std::string l; row < vertex->count && data.next(l);) {
            line = data.line;
            const auto w = parse::split_words(l);
            if (w.empty()) continue;
            if (skipped < skip_lines) {
                ++skipped;
                continue;
            }
            if (w.size() != table.values_per_point()) {
                throw parse::error_at(path, line, "expected " + std::to_string(table.values_per_point()) +
                                                      " vertex values, found " + std::to_string(w.size()));
            }
            values.resize(w.size());
            for (std::size_t k = 0; k < w.size(); ++k) values[k] = parse::number(w[k], path, line);
            table.set_point_values(row++, values, line);
        }
        if (row < vertex->count) {
            throw parse::error_at(path, line, "truncated: " + std::to_string(row) + " of " +
                                                  std::to_string(vertex->count) + " vertices");
        }
    } else {
        parse::check_count(vertex->count, table.point_size(), text.size() - data_offset - skip_bytes, path,
                           vertex->line, "vertices");
        table.set_from_interleaved(text.data() + data_offset + skip_bytes);
    }
    RecordedScan scan = table.to_scan(path.stem().string(), false);
    // A face element right after the vertices: its polygons as triangles (fans).
    const std::size_t vertex_index = static_cast<std::size_t>(vertex - elements.data());
    if (vertex_index + 1 < elements.size() && elements[vertex_index + 1].name == "face") {
        const PlyElement& face = elements[vertex_index + 1];
        if (!face.has_list || !face.properties.empty()) {
            throw parse::error_at(path, face.line, "the face element must hold one list of vertex indices");
        }
        scan.triangles = format == "ascii"
                             ? read_ascii_faces(text, data_offset, header_lines, skip_lines + vertex->count, face, scan.points.size(), path)
                             : read_binary_faces(text, data_offset + skip_bytes + vertex->count * table.point_size(), face,
                                                 scan.points.size(), path);
    }
    return scan;
}

}  // namespace nbv::drivers
