#include "commands/command_files.hpp"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "cli_support.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "session_dir.hpp"

namespace nbv::station {

SessionContents open_session(const std::string& dir, const std::string& what, std::filesystem::path* folder) {
    const std::filesystem::path resolved = require_session(dir, what);
    if (folder) *folder = resolved;
    try {
        return load_session_contents(resolved);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

void write_png(const std::filesystem::path& path, const cv::Mat& picture) {
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", picture, png)) throw InputError(path.string() + ": cannot encode the picture");
    try {
        drivers::write_file_atomically(path, std::string(png.begin(), png.end()));
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

WebServerOptions web_options(const std::string& address, const std::vector<std::string>& names) {
    WebServerOptions o;
    try {
        parse_web_address(address, o);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--web ") + e.what());
    }
    for (const std::string& name : names) {
        if (name.empty() || name.find_first_of(":/ \t[]@") != std::string::npos) {
            throw InputError("--web-name '" + name + "': expected a host name (no port, no scheme), e.g. robot.lab.example");
        }
    }
    o.host_names = names;
    o.static_dir = assets_dir() / "web";
    return o;
}

void add_web_name_option(CLI::App& cmd, std::vector<std::string>& names) {
    cmd.add_option("--web-name", names,
                   "With --web: another host name the station answers to, e.g. a DNS name of the robot "
                   "(IP addresses, localhost and this machine's own name always work; any other Host gets "
                   "421, so that a page of another site cannot read the station); repeatable");
}

}  // namespace nbv::station
