// parse::FileBytes: a file mapped read-only (POSIX mmap), or read where it cannot be mapped.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "parse_support.hpp"

namespace nbv::drivers::parse {

FileBytes::FileBytes(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw error_at(path, 0, "cannot open the file");
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        size_ = static_cast<std::size_t>(st.st_size);
        void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p != MAP_FAILED) data_ = static_cast<const char*>(p), mapped_ = true;
    }
    ::close(fd);
    if (!mapped_) {  // a pipe, a device, or a system that refuses: one read
        read_ = read_all(path);
        data_ = read_.data(), size_ = read_.size();
    }
}

FileBytes::~FileBytes() {
    if (mapped_) ::munmap(const_cast<char*>(data_), size_);
}

}  // namespace nbv::drivers::parse
