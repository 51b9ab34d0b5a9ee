// libFuzzer: a 3DTK .pose on any bytes, beside a valid one-point .3d (corpus: tests/fuzz/corpus/pose).
#include "fuzz_support.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path scan = [] {
        const auto f = nbv::fuzz::input_file("scan000.3d");
        const std::string point = "100 50 200\n";
        nbv::fuzz::write_input(f, reinterpret_cast<const std::uint8_t*>(point.data()), point.size());
        return f;
    }();
    return nbv::fuzz::read_input("scan000.pose", data, size, [](const std::filesystem::path&) { nbv::drivers::read_3dtk_scan(scan); });
}
