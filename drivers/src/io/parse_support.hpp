#pragma once
// Shared helpers of the file readers: errors that name the file and line, strict numbers.
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "nbv/drivers/io/scan_files.hpp"

namespace nbv::drivers::parse {

inline FileError error_at(const std::filesystem::path& path, std::size_t line, const std::string& what) {
    std::ostringstream os;
    os << path.string();
    if (line > 0) os << ":" << line;
    os << ": " << what;
    return FileError(os.str());
}

/// The whole file; throws FileError if it cannot be read, is empty or is not a regular file.
std::string read_all(const std::filesystem::path& path);

/// Whether something is at `path`, also where its status cannot be read (a loop of symbolic
/// links: reading it then says why, naming it).
inline bool something_at(const std::filesystem::path& path) {
    std::error_code ec;
    return std::filesystem::exists(path, ec) || ec;
}

/// `count` records of at least `bytes_each` bytes each (what `what` names: "points", "faces")
/// in `available` bytes; throws FileError naming the file and line where they cannot fit (a
/// corrupt or hostile header), before anything is allocated or read for them.
inline void check_count(std::uint64_t count, std::uint64_t bytes_each, std::uint64_t available,
                        const std::filesystem::path& path, std::size_t line, const std::string& what) {
    if (bytes_each > 0 && count > available / bytes_each) {
        throw error_at(path, line, "declares " + std::to_string(count) + " " + what + " of at least " +
                                       std::to_string(bytes_each) + " bytes each, but the " +
                                       std::to_string(available) + " bytes that follow hold at most " +
                                       std::to_string(available / bytes_each));
    }
}

inline std::vector<std::string> split_words(const std::string& line) {
    std::istringstream is(line);
    std::vector<std::string> words;
    for (std::string w; is >> w;) words.push_back(w);
    return words;
}

/// A number, the whole token; NaN and infinities parse (callers decide what they mean).
inline double number(const std::string& token, const std::filesystem::path& path, std::size_t line) {
    const char* begin = token.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0') throw error_at(path, line, "not a number: '" + token + "'");
    return v;
}

inline long integer(const std::string& token, const std::filesystem::path& path, std::size_t line) {
    const char* begin = token.c_str();
    char* end = nullptr;
    const long v = std::strtol(begin, &end, 10);
    if (end == begin || *end != '\0') throw error_at(path, line, "not an integer: '" + token + "'");
    return v;
}

/// A whole file's bytes, mapped read-only where the system allows it (no copy, no zero-filled
/// buffer: for large binary scans those page faults cost more than the decoding), else read.
/// Throws FileError if it cannot be read, is empty or is not a regular file. A mapped file must not be truncated by
/// another process while it is read (the reader would fault on the missing pages).
class FileBytes {
public:
    explicit FileBytes(const std::filesystem::path& path);
    ~FileBytes();
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    std::string_view view() const { return {data_, size_}; }

private:
    const char* data_ = nullptr;
    std::size_t size_ = 0;
    bool mapped_ = false;
    std::string read_;  ///< where the file could not be mapped
};

/// Reads `text` line by line from byte `pos`; `line` is the number of the line last read.
struct LineReader {
    std::string_view text;
    std::size_t pos = 0;
    std::size_t line = 0;

    /// The next line without its end ('\n' or "\r\n"); false at the end of the text.
    bool next(std::string& out) {
        if (pos >= text.size()) return false;
        std::size_t stop = text.find('\n', pos);
        if (stop == std::string_view::npos) stop = text.size();
        out.assign(text.substr(pos, stop - pos));
        if (!out.empty() && out.back() == '\r') out.pop_back();
        pos = stop + 1;
        ++line;
        return true;
    }
};

}  // namespace nbv::drivers::parse
