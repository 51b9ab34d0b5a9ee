// libFuzzer: read_ply on any bytes (tests/fuzz/corpus/ply holds real files to start from).
#include "fuzz_support.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return nbv::fuzz::read_input("scan.ply", data, size, [](const std::filesystem::path& f) { nbv::drivers::read_ply(f); });
}
