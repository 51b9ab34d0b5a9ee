#pragma once
// Session folders on disk. A command writes its session into SESSION.partial beside the target
// and moves it into place only when it is complete; an existing session is replaced only with
// --force, and a folder that holds anything but a session is never touched.
#include <filesystem>
#include <string>

namespace nbv::station {

/// Whether `dir` holds a session (poses.json or summary.json).
bool is_session_dir(const std::filesystem::path& dir);

/// Checks that `out` may receive a session and creates the fresh SESSION.partial folder (with
/// `subfolders`); returns its path. Throws InputError: `out` is a file, its parent folder is
/// missing or not writable, it holds a session and force is false, or it holds other files.
std::filesystem::path begin_session(const std::filesystem::path& out, bool force);

/// Moves the complete partial folder to `out`, replacing the old session there (if any).
void finish_session(const std::filesystem::path& partial, const std::filesystem::path& out);

/// Fails with an InputError unless `dir` is a session folder; `what` names the argument.
void require_session(const std::filesystem::path& dir, const std::string& what);

}  // namespace nbv::station
