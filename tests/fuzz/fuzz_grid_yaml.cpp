// libFuzzer: a session's grid.yaml (resolution and origin) on any bytes (corpus:
// tests/fuzz/corpus/grid_yaml).
#include <cstdint>
#include <string>

#include "nbv/drivers/io/scan_files.hpp"
#include "session_summary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        nbv::station::parse_grid_yaml(std::string(reinterpret_cast<const char*>(data), size), "grid.yaml");
    } catch (const nbv::drivers::FileError&) {
    }
    return 0;
}
