#pragma once
// Shared pieces of the command line: exit codes, the error type for bad input, number parsing
// that names what was wrong, and where the built-in assets live.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nbv/engine/math/pose2.hpp"

namespace nbv::station {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;    ///< the work itself failed
constexpr int kExitBadInput = 2;   ///< bad options, files or poses
constexpr int kExitLimit = 3;      ///< stopped by a limit (images, mission time, proposals)

/// Bad input from the user: printed as one line, exit code 2.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Splits "1.5,-2,30" into numbers (exactly `expected` of them unless it is 0); `what` names
/// the option in the error message.
std::vector<double> parse_number_list(const std::string& text, std::size_t expected,
                                      const std::string& what);
/// "WxH" in pixels, each 16 to 8192 (a picture's size); `what` names the option.
std::pair<int, int> parse_picture_size(const std::string& text, const std::string& what);

/// "X,Y,YAW" with X, Y in metres and YAW in degrees.
Pose2 parse_pose2(const std::string& text, const std::string& what);

/// The assets folder: $NBV_ASSETS_DIR, else the source tree's assets/.
std::filesystem::path assets_dir();
std::filesystem::path builtin_world_path();

/// Fails with an InputError unless `path` can be created (its folder exists and is writable).
void check_output_path(const std::filesystem::path& path);

}  // namespace nbv::station
