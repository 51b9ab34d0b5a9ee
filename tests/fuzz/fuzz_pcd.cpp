// libFuzzer: read_pcd on any bytes (tests/fuzz/corpus/pcd holds real files to start from).
#include "fuzz_support.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return nbv::fuzz::read_input("scan.pcd", data, size, [](const std::filesystem::path& f) { nbv::drivers::read_pcd(f); });
}
