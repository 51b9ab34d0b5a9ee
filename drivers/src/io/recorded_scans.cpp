#include "nbv/drivers/io/recorded_scans.hpp"

#include <algorithm>

#include "parse_support.hpp"

namespace nbv::drivers {
namespace {

const char* extension_of(RecordedFormat format) {
    switch (format) {
        case RecordedFormat::ThreeDtk: return ".3d";
        case RecordedFormat::Pcd: return ".pcd";
        case RecordedFormat::Ply: return ".ply";
    }
    return "";
}

}  // namespace

RecordedFormat recorded_format_from_name(const std::string& name) {
    if (name == "3dtk") return RecordedFormat::ThreeDtk;
    if (name == "pcd") return RecordedFormat::Pcd;
    if (name == "ply") return RecordedFormat::Ply;
    throw FileError("unknown scan format '" + name + "' (expected 3dtk, pcd or ply)");
}

const char* recorded_format_name(RecordedFormat format) {
    switch (format) {
        case RecordedFormat::ThreeDtk: return "3dtk";
        case RecordedFormat::Pcd: return "pcd";
        case RecordedFormat::Ply: return "ply";
    }
    return "?";
}

RecordedScan read_recorded_scan(const std::filesystem::path& path, RecordedFormat format) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext != extension_of(format)) {
        throw parse::error_at(path, 0, std::string("wrong format for the extension: expected a ") +
                                           extension_of(format) + " file for format " +
                                           recorded_format_name(format));
    }
    switch (format) {
        case RecordedFormat::ThreeDtk: return read_3dtk_scan(path);
        case RecordedFormat::Pcd: return read_pcd(path);
        case RecordedFormat::Ply: return read_ply(path);
    }
    throw FileError("unknown scan format");
}

std::vector<std::filesystem::path> list_recorded_scans(const std::filesystem::path& dir,
                                                       RecordedFormat format) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw FileError(dir.string() + ": not a directory");
    std::vector<std::filesystem::path> files;
    std::filesystem::directory_iterator it(dir, ec), end;
    if (ec) throw FileError(dir.string() + ": cannot list the directory: " + ec.message());
    for (; it != end; it.increment(ec)) {
        if (ec) throw FileError(dir.string() + ": cannot list the directory: " + ec.message());
        if (it->path().extension() != extension_of(format)) continue;
        // A scan's name that is no regular file (a loop of symbolic links, a directory, a FIFO)
        // is refused by the reader, naming it, rather than left out unseen.
        files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
        throw FileError(dir.string() + ": no " + extension_of(format) + " files for format " +
                        recorded_format_name(format));
    }
    return files;
}

}  // namespace nbv::drivers
