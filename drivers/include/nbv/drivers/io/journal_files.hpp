#pragma once
// An append-only journal: one record per line, each appended with one write and flushed to the
// disk (fdatasync) before append() returns, so that a process killed at any moment (kill -9, a
// power cut after the flush) leaves every record it appended whole, and at most a torn last line
// of the record being written. The records' content (JSON lines, say) is the caller's.
#include <filesystem>
#include <string>
#include <vector>

namespace nbv::drivers {

class JournalWriter {
public:
    /// Opens `path` for appending, creating it if needed. Throws FileError naming it.
    explicit JournalWriter(const std::filesystem::path& path);
    ~JournalWriter();
    JournalWriter(const JournalWriter&) = delete;
    JournalWriter& operator=(const JournalWriter&) = delete;

    /// Appends `record` (no newline in it) and a newline, then flushes to the disk. Throws
    /// FileError on a failed write (the disk full, say); a record is never half in the file
    /// except where the process dies within the write.
    void append(const std::string& record);
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
    int fd_ = -1;
};

struct JournalLines {
    std::vector<std::string> records;  ///< the whole lines, in order
    bool torn_tail = false;            ///< the file ended in a line without its newline (left out)
};

/// The journal's whole records. A last line without its newline (the process died writing it)
/// is left out and reported; nothing else is judged here. Throws FileError where the journal is
/// missing, not a regular file or unreadable.
JournalLines read_journal(const std::filesystem::path& path);

/// Flushes the folder's entries (a rename into it, a new file) to the disk. Throws FileError.
void sync_folder(const std::filesystem::path& dir);

}  // namespace nbv::drivers
