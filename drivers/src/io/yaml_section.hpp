#pragma once
// One mapping of a YAML file (robot files, RoSi calibration files) read key by key: each value
// checked for its type and range, every key not asked for refused, errors naming the file and the
// key's dotted path.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "parse_support.hpp"

namespace nbv::drivers {

using nlohmann::json;

/// Reads the keys of one mapping, each checked against its range, and refuses the others.
class Section {
public:
    /// `unknown`: what a key not asked for is called ("is not a robot file key ...").
    Section(const json& node, std::string where, const std::filesystem::path& path,
            std::string unknown = "is not a robot file key (docs/ROBOT.md)")
        : node_(node), where_(std::move(where)), path_(path), unknown_(std::move(unknown)) {
        if (!node.is_object()) throw error("", "must be a mapping of keys");
    }
    ~Section() = default;

    void finish() const {
        for (const auto& [key, value] : node_.items()) {
            if (!known_.count(key)) throw error(key, unknown_);
        }
    }
    std::string text(const std::string& key, const std::string& value) {
        if (!has(key)) return value;
        if (!node_.at(key).is_string()) throw error(key, "must be a text");
        return node_.at(key).get<std::string>();
    }
    bool boolean(const std::string& key, bool value) {
        if (!has(key)) return value;
        if (!node_.at(key).is_boolean()) throw error(key, "must be true or false");
        return node_.at(key).get<bool>();
    }
    bool has(const std::string& key) {
        known_.insert(key);
        return node_.contains(key) && !node_.at(key).is_null();
    }
    double number(const std::string& key, double value, double lo, double hi) {
        if (!has(key)) return value;
        const json& v = node_.at(key);
        if (!v.is_number()) throw error(key, "must be a number");
        const double x = v.get<double>();
        if (!(x >= lo && x <= hi)) throw error(key, "must be in [" + text_of(lo) + ", " + text_of(hi) + "], not " + text_of(x));
        return x;
    }
    std::vector<double> numbers(const std::string& key, std::size_t n, const std::vector<double>& value, double lo,
                                double hi) {
        if (!has(key)) return value;
        return list(node_.at(key), key, n, lo, hi);
    }
    std::vector<double> list(const json& v, const std::string& key, std::size_t n, double lo, double hi) const {
        if (!v.is_array() || v.size() != n) throw error(key, "must be a list of " + std::to_string(n) + " numbers");
        std::vector<double> out;
        for (const json& x : v) {
            if (!x.is_number() || !(x.get<double>() >= lo && x.get<double>() <= hi)) {
                throw error(key, "must hold numbers in [" + text_of(lo) + ", " + text_of(hi) + "]");
            }
            out.push_back(x.get<double>());
        }
        return out;
    }
    const json& node(const std::string& key) {
        known_.insert(key);
        return node_.at(key);
    }
    std::string child(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
    FileError error(const std::string& key, const std::string& what) const {
        const std::string name = key.empty() ? where_ : child(key);
        return parse::error_at(path_, 0, (name.empty() ? "the file" : "'" + name + "'") + " " + what);
    }

private:
    static std::string text_of(double x) {
        char b[32];
        std::snprintf(b, sizeof(b), "%g", x);
        return b;
    }
    const json& node_;
    std::string where_;
    const std::filesystem::path& path_;
    std::string unknown_;
    std::set<std::string> known_;
};

}  // namespace nbv::drivers
