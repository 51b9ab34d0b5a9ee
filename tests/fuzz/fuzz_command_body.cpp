// libFuzzer: the web station's command bodies (POST /api/override and /api/door) on any bytes:
// the first byte picks the command, the rest is the body (corpus: tests/fuzz/corpus/command_body).
// A body may be refused with std::invalid_argument (answered 400); anything else is a finding.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "web/command_bodies.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string body(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        if (data[0] & 1) {
            nbv::station::parse_door_body("application/json", body);
        } else {
            nbv::station::parse_override_body("application/json; charset=utf-8", body);
        }
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
