#pragma once
// What every fuzz target shares: the readers take files, so each input is written to a file of
// its own in /dev/shm (a folder per process) and read back through the real path. A reader may
// end in FileError; anything else escapes to libFuzzer, which reports it.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "nbv/drivers/io/scan_files.hpp"

namespace nbv::fuzz {

/// NAME in this process's folder under /dev/shm (or the temp folder where there is none).
inline std::filesystem::path input_file(const std::string& name) {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    const std::filesystem::path dir = base / ("nbv-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / name;
}

inline void write_input(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

/// Writes the input to `name` and calls `read(path)`; a FileError is a fine answer.
template <typename Read>
int read_input(const char* name, const std::uint8_t* data, std::size_t size, Read read) {
    static const std::filesystem::path file = input_file(name);
    write_input(file, data, size);
    try {
        read(file);
    } catch (const drivers::FileError&) {
    }
    return 0;
}

}  // namespace nbv::fuzz
