#include "session_dir.hpp"

#include <unistd.h>

#include "cli_support.hpp"

namespace nbv::station {

namespace fs = std::filesystem;

bool is_session_dir(const fs::path& dir) {
    std::error_code ec;
    return fs::is_directory(dir, ec) &&
           (fs::is_regular_file(dir / "poses.json", ec) || fs::is_regular_file(dir / "summary.json", ec));
}

fs::path begin_session(const fs::path& out, bool force) {
    std::error_code ec;
    const fs::path target = out.has_filename() ? out : out.parent_path();
    const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    if (!fs::is_directory(parent, ec)) {
        throw InputError("session '" + out.string() + "': folder '" + parent.string() + "' does not exist");
    }
    if (::access(parent.c_str(), W_OK) != 0) {
        throw InputError("session '" + out.string() + "': folder '" + parent.string() + "' is not writable");
    }
    if (fs::exists(target, ec)) {
        if (!fs::is_directory(target, ec)) {
            throw InputError("session '" + out.string() + "' is a file, not a session folder");
        }
        if (is_session_dir(target)) {
            if (!force) {
                throw InputError("session '" + out.string() +
                                 "' already holds a session; use --force to replace it");
            }
        } else if (!fs::is_empty(target, ec)) {
            throw InputError("session '" + out.string() +
                             "' is a folder with other files (no poses.json or summary.json); not touched");
        }
    }
    fs::path partial = target;
    partial += ".partial";
    fs::remove_all(partial, ec);
    if (!fs::create_directories(partial / "images", ec)) {
        throw InputError("session '" + out.string() + "': cannot create '" + partial.string() + "': " + ec.message());
    }
    return partial;
}

void finish_session(const fs::path& partial, const fs::path& out) {
    const fs::path target = out.has_filename() ? out : out.parent_path();
    fs::path old = target;
    old += ".old";
    std::error_code ec;
    fs::remove_all(old, ec);
    if (fs::exists(target)) fs::rename(target, old);
    fs::rename(partial, target);
    fs::remove_all(old, ec);
}

void require_session(const fs::path& dir, const std::string& what) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) throw InputError(what + " '" + dir.string() + "' does not exist");
    if (!is_session_dir(dir)) {
        throw InputError(what + " '" + dir.string() + "' is not a session (no poses.json or summary.json)");
    }
}

}  // namespace nbv::station
