// PLY point clouds and meshes: the vertex element (ascii or binary little endian).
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

}  // namespace

RecordedScan read_ply(const std::filesystem::path& path) {
    const std::string text = parse::read_all(path);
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
            elements.push_back({w[1], static_cast<std::size_t>(count), {}, false, line});
        } else if (w[0] == "property") {
            if (elements.empty()) throw parse::error_at(path, line, "property before any element");
            PlyElement& e = elements.back();
            if (w.size() >= 2 && w[1] == "list") {
                e.has_list = true;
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
        skip_bytes += record * e.count, skip_lines += e.count;
    }
    if (!vertex) throw parse::error_at(path, header_lines, "no vertex element");
    if (vertex->has_list) throw parse::error_at(path, vertex->line, "vertex element with a list property");
    FieldTable table(vertex->properties, vertex->count, path, vertex->line);
    if (format == "ascii") {
        std::size_t row = 0, skipped = 0;
        parse::LineReader data{text, data_offset, header_lines};
        line = header_lines;
        std::vector<double> values(table.values_per_point());
        for (std::string l; row < vertex->count && data.next(l);) {
            line = data.line;
            const auto w = parse::split_words(l);
            if (w.empty()) continue;
            if (skipped < skip_lines) {
                ++skipped;
                continue;
            }
            if (w.size() != values.size()) {
                throw parse::error_at(path, line, "expected " + std::to_string(values.size()) +
                                                      " vertex values, found " + std::to_string(w.size()));
            }
            for (std::size_t k = 0; k < w.size(); ++k) values[k] = parse::number(w[k], path, line);
            table.set_point_values(row++, values, line);
        }
        if (row < vertex->count) {
            throw parse::error_at(path, line, "truncated: " + std::to_string(row) + " of " +
                                                  std::to_string(vertex->count) + " vertices");
        }
    } else {
        const std::size_t need = skip_bytes + vertex->count * table.point_size();
        if (text.size() - data_offset < need) {
            throw parse::error_at(path, vertex->line, "truncated binary data: " +
                                                          std::to_string(text.size() - data_offset) +
                                                          " bytes, at least " + std::to_string(need) +
                                                          " expected");
        }
        table.set_from_interleaved(text.data() + data_offset + skip_bytes);
    }
    return table.to_scan(path.stem().string(), false);
}

}  // namespace nbv::drivers
