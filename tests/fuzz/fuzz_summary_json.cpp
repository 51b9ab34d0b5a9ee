// libFuzzer: a session's summary.json as review and the views read it (station/src/session_summary),
// on any bytes (corpus: tests/fuzz/corpus/summary_json).
#include <cstdint>
#include <string>

#include "nbv/drivers/io/scan_files.hpp"
#include "session_summary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        nbv::station::parse_session_summary(std::string(reinterpret_cast<const char*>(data), size), "summary.json");
    } catch (const nbv::drivers::FileError&) {
    }
    return 0;
}
