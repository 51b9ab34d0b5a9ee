// libFuzzer: a 3DTK scan (.3d, no .pose beside it) on any bytes (corpus: tests/fuzz/corpus/threedtk).
#include "fuzz_support.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return nbv::fuzz::read_input("scan000.3d", data, size, [](const std::filesystem::path& f) { nbv::drivers::read_3dtk_scan(f); });
}
