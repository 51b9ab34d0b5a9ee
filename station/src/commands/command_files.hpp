#pragma once
// Files the viewing commands (render, review, export) share: a session opened for viewing and a
// picture written out, each failing with an InputError (exit 2) that names the file.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "render/session_scene.hpp"

namespace nbv::station {

/// The session in `dir` (must be a session folder; `what` names the argument), loaded.
SessionContents open_session(const std::string& dir, const std::string& what);

/// Encodes `picture` as PNG and writes it atomically.
void write_png(const std::filesystem::path& path, const cv::Mat& picture);

}  // namespace nbv::station
