#include "nbv/drivers/io/journal_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "nbv/drivers/io/scan_files.hpp"
#include "parse_support.hpp"

namespace nbv::drivers {

JournalWriter::JournalWriter(const std::filesystem::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw FileError("cannot open the journal '" + path.string() + "': " + std::strerror(errno));
}

JournalWriter::~JournalWriter() {
    if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::append(const std::string& record) {
    if (record.find('\n') != std::string::npos) {
        throw FileError("journal '" + path_.string() + "': a record must be one line");
    }
    const std::string line = record + "\n";
    std::size_t done = 0;
    while (done < line.size()) {
        const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw FileError("writing the journal '" + path_.string() + "' failed: " + std::strerror(errno));
        done += static_cast<std::size_t>(n);
    }
    if (::fdatasync(fd_) != 0) {
        throw FileError("flushing the journal '" + path_.string() + "' failed: " + std::strerror(errno));
    }
}

JournalLines read_journal(const std::filesystem::path& path) {
    const std::string text = parse::read_all(path);  // names the file where it is no regular one
    JournalLines out;
    std::size_t from = 0;
    while (from < text.size()) {
        const std::size_t end = text.find('\n', from);
        if (end == std::string::npos) {
            out.torn_tail = true;
            break;
        }
        if (end > from) out.records.push_back(text.substr(from, end - from));
        from = end + 1;
    }
    return out;
}

void sync_folder(const std::filesystem::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) throw FileError("cannot open the folder '" + dir.string() + "': " + std::strerror(errno));
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) throw FileError("flushing the folder '" + dir.string() + "' failed: " + std::strerror(err));
}

}  // namespace nbv::drivers
