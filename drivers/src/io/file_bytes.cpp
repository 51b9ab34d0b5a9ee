// parse::FileBytes: a file mapped read-only (POSIX mmap), or read where it cannot be mapped;
// parse::read_all. Only regular files are read: a FIFO would block the reader forever, a
// directory or a device is no scan.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "parse_support.hpp"

namespace nbv::drivers::parse {
namespace {

// An open descriptor of a regular file and its size; throws FileError naming what it is not.
// Opened without blocking, so that a FIFO is refused instead of waiting for a writer.
struct RegularFile {
    int fd = -1;
    std::size_t size = 0;
    explicit RegularFile(const std::filesystem::path& path) {
        fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
        if (fd < 0) {
            const int e = errno;
            throw error_at(path, 0, e == ELOOP ? "cannot open the file: a loop of symbolic links"
                                               : std::string("cannot open the file: ") + std::strerror(e));
        }
        const auto refuse = [&](const char* why) {  // (no destructor runs for a throwing constructor)
            ::close(fd);
            return error_at(path, 0, why);
        };
        struct stat st {};
        if (::fstat(fd, &st) != 0) throw refuse("cannot read the file's status");
        if (S_ISDIR(st.st_mode)) throw refuse("a directory, not a file");
        if (!S_ISREG(st.st_mode)) throw refuse("not a regular file (a FIFO, socket or device)");
        if (st.st_size <= 0) throw refuse("the file is empty");
        size = static_cast<std::size_t>(st.st_size);
    }
    ~RegularFile() { ::close(fd); }
    RegularFile(const RegularFile&) = delete;
    RegularFile& operator=(const RegularFile&) = delete;

    std::string read_all(const std::filesystem::path& path) const {
        std::string content(size, '\0');
        std::size_t done = 0;
        while (done < size) {
            const ssize_t n = ::pread(fd, content.data() + done, size - done, static_cast<off_t>(done));
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) throw error_at(path, 0, "cannot read the file");
            done += static_cast<std::size_t>(n);
        }
        return content;
    }
};

}  // namespace

std::string read_all(const std::filesystem::path& path) { return RegularFile(path).read_all(path); }

FileBytes::FileBytes(const std::filesystem::path& path) {
    const RegularFile file(path);
    size_ = file.size;
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd, 0);
    if (p != MAP_FAILED) {
        data_ = static_cast<const char*>(p), mapped_ = true;
    } else {  // a system that refuses: one read
        read_ = file.read_all(path);
        data_ = read_.data(), size_ = read_.size();
    }
}

FileBytes::~FileBytes() {
    if (mapped_) ::munmap(const_cast<char*>(data_), size_);
}

}  // namespace nbv::drivers::parse
