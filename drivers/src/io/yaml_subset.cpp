#include "yaml_subset.hpp"

#include <cstdlib>
#include <vector>

#include "parse_support.hpp"

namespace nbv::drivers {
namespace {

using nlohmann::json;

struct Line {
    int indent = 0;
    std::string text;
    std::size_t number = 0;
};

/// The text without a comment ("#" at the start or after a space, outside quotes).
std::string strip_comment(const std::string& s) {
    char quote = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        if (quote) {
            if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
            quote = c;
        } else if (c == '#' && (i == 0 || s[i - 1] == ' ')) {
            return s.substr(0, i);
        }
    }
    return s;
}

std::vector<Line> split_lines(const std::string& text, const std::filesystem::path& path) {
    std::vector<Line> out;
    std::size_t number = 0, start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string s = strip_comment(text.substr(start, end - start));
        start = end + 1;
        ++number;
        while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t')) s.pop_back();
        const std::size_t first = s.find_first_not_of(' ');
        if (first == std::string::npos) continue;
        if (s[first] == '\t') throw parse::error_at(path, number, "a tab in the indentation (use spaces)");
        if (s.compare(first, 3, "---") == 0 && out.empty()) continue;  // a document start
        out.push_back({static_cast<int>(first), s.substr(first), number});
    }
    return out;
}

class Parser {
public:
    Parser(const std::vector<Line>& lines, const std::filesystem::path& path) : lines_(lines), path_(path) {}

    json document() {
        if (lines_.empty()) throw parse::error_at(path_, 0, "no content");
        const json v = block(lines_[0].indent);
        if (i_ < lines_.size()) throw error("unexpected indentation");
        return v;
    }

private:
    bool is_item(const Line& l) const { return l.text == "-" || l.text.rfind("- ", 0) == 0; }
    FileError error(const std::string& what) const {
        return parse::error_at(path_, i_ < lines_.size() ? lines_[i_].number : lines_.back().number, what);
    }

    json block(int indent) { return is_item(lines_[i_]) ? sequence(indent) : mapping(indent); }

    /// The value after "key:" or "-": inline, or the block indented under it, or null.
    json rest_value(const std::string& rest, int indent, std::size_t number) {
        if (!rest.empty()) return value(rest, number);
        if (i_ < lines_.size() && lines_[i_].indent > indent) return block(lines_[i_].indent);
        return nullptr;
    }

    json mapping(int indent) {
        json out = json::object();
        while (i_ < lines_.size() && lines_[i_].indent == indent && !is_item(lines_[i_])) {
            const Line& l = lines_[i_];
            std::size_t colon = l.text.find(": ");
            if (colon == std::string::npos && l.text.back() == ':') colon = l.text.size() - 1;
            if (colon == std::string::npos || colon == 0) throw error("expected 'key: value'");
            const std::string key = l.text.substr(0, colon);
            if (key.find_first_of("\"'[]{}&*!|>") != std::string::npos) throw error("unsupported key '" + key + "'");
            if (out.contains(key)) throw error("duplicate key '" + key + "'");
            std::string rest = colon + 1 < l.text.size() ? l.text.substr(colon + 2) : "";
            rest.erase(0, rest.find_first_not_of(' '));
            ++i_;
            out[key] = rest_value(rest, indent, l.number);
        }
        if (i_ < lines_.size() && lines_[i_].indent > indent) throw error("unexpected indentation");
        return out;
    }

    json sequence(int indent) {
        json out = json::array();
        while (i_ < lines_.size() && lines_[i_].indent == indent && is_item(lines_[i_])) {
            const Line& l = lines_[i_];
            std::string rest = l.text.size() > 1 ? l.text.substr(2) : "";
            rest.erase(0, rest.find_first_not_of(' '));
            if (rest.find(": ") != std::string::npos || (!rest.empty() && rest.back() == ':')) {
                throw error("a mapping inside a sequence is not supported");
            }
            ++i_;
            out.push_back(rest_value(rest, indent, l.number));
        }
        if (i_ < lines_.size() && lines_[i_].indent > indent) throw error("unexpected indentation");
        return out;
    }

    json value(const std::string& s, std::size_t number) {
        if (s[0] == '[') {
            std::size_t at = 0;
            json v = flow(s, at, number);
            while (at < s.size() && s[at] == ' ') ++at;
            if (at != s.size()) throw parse::error_at(path_, number, "text after the closing ']'");
            return v;
        }
        return scalar(s, number);
    }

    json flow(const std::string& s, std::size_t& at, std::size_t number) {
        json out = json::array();
        ++at;  // '['
        for (;;) {
            while (at < s.size() && s[at] == ' ') ++at;
            if (at >= s.size()) throw parse::error_at(path_, number, "a '[' without its ']'");
            if (s[at] == ']' && out.empty()) return ++at, out;
            if (s[at] == '[') {
                out.push_back(flow(s, at, number));
            } else {
                std::size_t end = at;
                char quote = (s[at] == '"' || s[at] == '\'') ? s[at] : 0;
                if (quote) end = s.find(quote, at + 1) + 1;
                if (quote && end == 0) throw parse::error_at(path_, number, "an unclosed quote");
                end = s.find_first_of(",]", end);
                if (end == std::string::npos) throw parse::error_at(path_, number, "a '[' without its ']'");
                std::string item = s.substr(at, end - at);
                while (!item.empty() && item.back() == ' ') item.pop_back();
                if (item.empty()) throw parse::error_at(path_, number, "an empty item in a list");
                out.push_back(scalar(item, number));
                at = end;
            }
            while (at < s.size() && s[at] == ' ') ++at;
            if (at < s.size() && s[at] == ',') {
                ++at;
            } else if (at < s.size() && s[at] == ']') {
                return ++at, out;
            } else {
                throw parse::error_at(path_, number, "expected ',' or ']' in a list");
            }
        }
    }

    json scalar(const std::string& s, std::size_t number) {
        if (s[0] == '"' || s[0] == '\'') {
            if (s.size() < 2 || s.back() != s[0]) throw parse::error_at(path_, number, "an unclosed quote");
            return s.substr(1, s.size() - 2);
        }
        if (std::string("&*!|>{%@`").find(s[0]) != std::string::npos) {
            throw parse::error_at(path_, number, "unsupported YAML: '" + s + "'");
        }
        if (s == "true" || s == "false") return s == "true";
        if (s == "null" || s == "~") return nullptr;
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end != s.c_str() && *end == '\0') return v;
        return s;
    }

    const std::vector<Line>& lines_;
    const std::filesystem::path& path_;
    std::size_t i_ = 0;
};

}  // namespace

nlohmann::json parse_yaml_subset(const std::string& text, const std::filesystem::path& path) {
    const std::vector<Line> lines = split_lines(text, path);
    return Parser(lines, path).document();
}

}  // namespace nbv::drivers
