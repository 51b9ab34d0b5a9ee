#include "session_dir.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include "cli_support.hpp"

namespace nbv::station {

namespace fs = std::filesystem;

namespace {

/// Anything in a partial session folder but an empty images/ (what a run that failed before
/// its first image leaves).
bool holds_work(const fs::path& partial) {
    std::error_code ec;
    if (!fs::is_directory(fs::symlink_status(partial, ec))) return true;
    for (const fs::directory_entry& e : fs::directory_iterator(partial, ec)) {
        if (e.path().filename() != "images" || !fs::is_directory(e.symlink_status(ec)) || !fs::is_empty(e.path(), ec)) {
            return true;
        }
    }
    return ec.value() != 0;
}

}  // namespace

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
    const fs::path partial = partial_of(target);
    if (fs::exists(fs::symlink_status(partial, ec))) {
        if (!force && holds_work(partial)) {
            throw InputError("session '" + out.string() + "': '" + partial.string() + "' holds " +
                             (is_session_dir(partial) ? "an unfinished session (a mission killed or still running)"
                                                      : "files of an unfinished session") +
                             "; continue it with `station explore --resume " + out.string() +
                             "`, review it with `station review " + out.string() +
                             "`, or replace it with --force");
        }
        fs::remove_all(partial, ec);
    }
    if (!fs::create_directories(partial / "images", ec)) {
        throw InputError("session '" + out.string() + "': cannot create '" + partial.string() + "': " + ec.message());
    }
    return partial;
}

fs::path partial_of(const fs::path& out) {
    fs::path partial = out.has_filename() ? out : out.parent_path();
    partial += ".partial";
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

fs::path require_session(const fs::path& dir, const std::string& what) {
    std::error_code ec;
    if (is_session_dir(dir)) {
        const fs::path partial = partial_of(dir);
        if (is_session_dir(partial)) {
            spdlog::warn("{} '{}': an unfinished session is beside it in '{}' (continue it with `station explore "
                         "--resume {}`)", what, dir.string(), partial.string(), dir.string());
        }
        return dir;
    }
    const fs::path partial = partial_of(dir);
    if (dir.has_filename() && is_session_dir(partial)) {
        spdlog::warn("{} '{}' is unfinished (its mission was killed or still runs): read from '{}'", what,
                     dir.string(), partial.string());
        return partial;
    }
    if (!fs::exists(dir, ec)) throw InputError(what + " '" + dir.string() + "' does not exist");
    throw InputError(what + " '" + dir.string() + "' is not a session (no poses.json or summary.json)");
}

}  // namespace nbv::station
