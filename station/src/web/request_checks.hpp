#pragma once
// What the web station checks in a request before it serves it, as pure functions of the
// request's header values (no sockets, no server): the operator token it carries, whether its
// Host names this station (a DNS-rebinding page names another), and whether a command's Origin
// is the station's own page (a cross-site form or fetch names another).
#include <optional>
#include <string>
#include <vector>

namespace nbv::station {

/// The token a request carries: "Authorization: Bearer T" or the cookie nbv_token=T.
std::optional<std::string> carried_token(const std::string& authorization, const std::string& cookies);

/// a == b without an early exit (the time does not tell how much of a guess was right).
bool equal_in_constant_time(const std::string& a, const std::string& b);

/// The names the station answers to. An address written as digits (IPv4, or IPv6 in brackets)
/// always: no DNS lookup stands between it and this machine, so no rebinding can forge it.
/// Of names: localhost (and *.localhost), the name it listens on, this machine's host name
/// (and NAME.local) and the extra names given.
class StationNames {
public:
    StationNames(const std::string& listen_host, int port, std::vector<std::string> extra_names = {});

    /// The Host header's value ("name", "name:port", "[v6]:port") names this station; an empty
    /// value (HTTP/1.0, no Host) passes: browsers, the only clients rebinding can steer, send one.
    bool host_allowed(const std::string& host_header) const;
    /// An Origin header's value is this station's own page: http, one of its names, its port.
    /// An absent Origin ("") passes: tools such as curl send none, and browsers send one with
    /// every cross-origin request.
    bool origin_allowed(const std::string& origin) const;

private:
    bool name_allowed(std::string name) const;

    std::vector<std::string> names_;  ///< lower case
    int port_;
};

}  // namespace nbv::station
