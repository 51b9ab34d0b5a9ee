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
/// images/); returns its path. Throws InputError: `out` is a file, its parent folder is
/// missing or not writable, it holds a session and force is false, it holds other files, or
/// SESSION.partial holds anything and force is false (an unfinished session: nothing is deleted
/// without --force).
std::filesystem::path begin_session(const std::filesystem::path& out, bool force);

/// Moves the complete partial folder to `out`, replacing the old session there (if any).
void finish_session(const std::filesystem::path& partial, const std::filesystem::path& out);

/// The folder a session `out` is written in until it is complete: OUT.partial beside it.
std::filesystem::path partial_of(const std::filesystem::path& out);

/// The session folder `dir` names: `dir` itself, or where `dir` is no session but DIR.partial
/// holds one (a mission killed, or still running), that one (with a warning). Fails with an
/// InputError otherwise; `what` names the argument.
std::filesystem::path require_session(const std::filesystem::path& dir, const std::string& what);

}  // namespace nbv::station
