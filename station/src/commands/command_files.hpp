#pragma once
// What the commands share: a session opened for viewing and a picture written out (render,
// review, export), and the web station's options from --web (explore, review), each failing with
// an InputError (exit 2) that names the file or the option.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/session_scene.hpp"
#include "web/web_server.hpp"

namespace nbv::station {

/// The session `dir` names (require_session: the folder, or an unfinished DIR.partial; `what`
/// names the argument), loaded; `folder`, where given, receives the folder read.
SessionContents open_session(const std::string& dir, const std::string& what,
                             std::filesystem::path* folder = nullptr);

/// Encodes `picture` as PNG and writes it atomically.
void write_png(const std::filesystem::path& path, const cv::Mat& picture);
/// --web HOST:PORT (and --web-name NAME...) as the web server's options, serving the page from
/// the assets' web/ folder; throws InputError naming the option that is wrong.
WebServerOptions web_options(const std::string& address, const std::vector<std::string>& names = {});

/// Adds --web-name (repeatable) to a command that serves the web station.
void add_web_name_option(CLI::App& cmd, std::vector<std::string>& names);

}  // namespace nbv::station
