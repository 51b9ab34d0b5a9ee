// libFuzzer: a robot file (YAML subset) on any bytes (corpus: tests/fuzz/corpus/robot_yaml),
// its robot, its RoSi devices (and, where named, their calibration file) and its base device as
// each is read.
#include "fuzz_support.hpp"
#include "nbv/drivers/io/base_device_files.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/rosi_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return nbv::fuzz::read_input("robot.yaml", data, size, [](const std::filesystem::path& f) {
        try {
            nbv::drivers::read_robot_file(f);
        } catch (const nbv::drivers::FileError&) {
        }
        nbv::drivers::read_robot_rosi(f);
        nbv::drivers::read_robot_base_device(f);
    });
}
