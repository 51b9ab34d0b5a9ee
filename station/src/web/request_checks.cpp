#include "web/request_checks.hpp"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>

namespace nbv::station {
namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool is_ipv4(const std::string& s) {
    in_addr a{};
    return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

bool is_ipv6(const std::string& s) {
    in6_addr a{};
    return inet_pton(AF_INET6, s.c_str(), &a) == 1;
}

struct Authority {
    std::string name;  ///< without brackets
    bool bracketed = false;
    std::optional<int> port;
    bool valid = false;
};

// "name", "name:port", "[v6]", "[v6]:port".
Authority split_authority(const std::string& text) {
    Authority a;
    std::string rest;
    if (!text.empty() && text.front() == '[') {
        const std::size_t close = text.find(']');
        if (close == std::string::npos) return a;
        a.name = text.substr(1, close - 1), a.bracketed = true;
        rest = text.substr(close + 1);
    } else {
        const std::size_t colon = text.find(':');
        a.name = text.substr(0, colon);
        rest = colon == std::string::npos ? "" : text.substr(colon);
    }
    if (!rest.empty()) {
        if (rest.front() != ':' || rest.size() < 2 || rest.size() > 6) return a;
        int port = 0;
        for (std::size_t i = 1; i < rest.size(); ++i) {
            if (!std::isdigit(static_cast<unsigned char>(rest[i]))) return a;
            port = 10 * port + (rest[i] - '0');
        }
        if (port > 65535) return a;
        a.port = port;
    }
    a.valid = !a.name.empty() && (!a.bracketed || is_ipv6(a.name));
    return a;
}

}  // namespace

std::optional<std::string> carried_token(const std::string& authorization, const std::string& cookies) {
    if (authorization.rfind("Bearer ", 0) == 0) return authorization.substr(7);
    for (std::size_t from = 0; from < cookies.size();) {
        std::size_t end = cookies.find(';', from);
        if (end == std::string::npos) end = cookies.size();
        std::string item = cookies.substr(from, end - from);
        item.erase(0, item.find_first_not_of(' '));
        if (item.rfind("nbv_token=", 0) == 0) return item.substr(10);
        from = end + 1;
    }
    return std::nullopt;
}

bool equal_in_constant_time(const std::string& a, const std::string& b) {
    if (a.size() != b.size()) return false;
    unsigned char diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
    return diff == 0;
}

StationNames::StationNames(const std::string& listen_host, int port, std::vector<std::string> extra_names)
    : names_(std::move(extra_names)), port_(port) {
    names_.push_back(listen_host);
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) == 0 && host[0]) {
        names_.emplace_back(host);
        names_.push_back(std::string(host) + ".local");
    }
    for (std::string& n : names_) n = lower(n);
}

bool StationNames::name_allowed(std::string name) const {
    name = lower(std::move(name));
    if (!name.empty() && name.back() == '.') name.pop_back();  // "localhost." is localhost
    if (is_ipv4(name) || is_ipv6(name)) return true;
    if (name == "localhost" || name.ends_with(".localhost")) return true;
    return std::find(names_.begin(), names_.end(), name) != names_.end();
}

bool StationNames::host_allowed(const std::string& host_header) const {
    if (host_header.empty()) return true;
    const Authority a = split_authority(host_header);
    return a.valid && name_allowed(a.name);
}

bool StationNames::origin_allowed(const std::string& origin) const {
    if (origin.empty()) return true;
    const std::string scheme = "http://";
    if (lower(origin.substr(0, scheme.size())) != scheme) return false;  // also "null"
    const Authority a = split_authority(origin.substr(scheme.size()));
    return a.valid && name_allowed(a.name) && a.port.value_or(80) == port_;
}

}  // namespace nbv::station
