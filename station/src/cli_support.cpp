#include "cli_support.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace nbv::station {

std::vector<double> parse_number_list(const std::string& text, std::size_t expected,
                                      const std::string& what) {
    std::vector<double> values;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(item.c_str(), &end);
        if (item.empty() || end != item.c_str() + item.size() || errno == ERANGE ||
            !std::isfinite(value)) {
            throw InputError(what + ": '" + item + "' in '" + text + "' is not a number");
        }
        values.push_back(value);
    }
    if (!text.empty() && text.back() == ',') {
        throw InputError(what + ": '" + text + "' ends with a comma");
    }
    if (expected != 0 && values.size() != expected) {
        throw InputError(what + ": expected " + std::to_string(expected) +
                         " comma-separated numbers, got '" + text + "'");
    }
    return values;
}

std::pair<int, int> parse_picture_size(const std::string& text, const std::string& what) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w < 16 ||
        h < 16 || w > 8192 || h > 8192) {
        throw InputError(what + " '" + text + "': expected WxH, each 16 to 8192 pixels (e.g. 1280x720)");
    }
    return {w, h};
}

Pose2 parse_pose2(const std::string& text, const std::string& what) {
    const auto v = parse_number_list(text, 3, what + " (X,Y,YAW: metres, metres, degrees)");
    return {v[0], v[1], wrap_angle(deg_to_rad(v[2]))};
}

std::filesystem::path assets_dir() {
    if (const char* env = std::getenv("NBV_ASSETS_DIR"); env && *env) return env;
    return NBV_SOURCE_ASSETS_DIR;
}

std::filesystem::path builtin_world_path() { return assets_dir() / "worlds" / "building.obj"; }

void check_output_path(const std::filesystem::path& path) {
    const std::filesystem::path dir =
        path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
        throw InputError("output '" + path.string() + "': folder '" + dir.string() +
                         "' does not exist");
    }
    if (std::filesystem::is_directory(path, ec)) {
        throw InputError("output '" + path.string() + "' is a folder");
    }
    if (::access(dir.c_str(), W_OK) != 0) {
        throw InputError("output '" + path.string() + "': folder '" + dir.string() +
                         "' is not writable");
    }
}

}  // namespace nbv::station
