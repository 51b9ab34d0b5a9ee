// libFuzzer: a session's poses.json on any bytes (corpus: tests/fuzz/corpus/poses_json).
#include "fuzz_support.hpp"
#include "nbv/drivers/io/session_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return nbv::fuzz::read_input("poses.json", data, size, [](const std::filesystem::path& f) { nbv::drivers::read_poses_json(f); });
}
