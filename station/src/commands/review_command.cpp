#include "commands/review_command.hpp"

#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "commands/command_files.hpp"
#include "render/session_views.hpp"
#include "session_dir.hpp"
#include "session_summary.hpp"
#include "signal_watch.hpp"
#include "web/live_views.hpp"
#include "web/review_backend.hpp"
#include "web/web_server.hpp"

namespace nbv::station {
namespace {

struct ReviewArguments {
    std::string session, out, size = "1280x720", views = "top,iso,grid,ratings";
    bool force = false;
    std::string web;  ///< HOST:PORT: serve the session on the web station instead
    std::vector<std::string> web_names;  ///< more host names it answers to
};

// What summary.json says (a partial session has none).
void print_summary(const std::filesystem::path& file) {
    std::optional<std::string> text;
    SessionSummary s;
    try {
        text = drivers::read_optional_file(file);
        if (text) s = parse_session_summary(*text, file.string());
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    if (!text) {
        std::printf("summary: none (a partial session: no summary.json)\n");
        return;
    }
    std::printf("outcome: %s%s\n", s.finished ? "finished" : s.end == "running" ? "running (unfinished)" : "not finished",
                s.end_reason.empty() ? "" : (": " + s.end_reason).c_str());
    std::printf("path %.1f m, mission time %.1f min, %d refused motions\n", s.path_length_m, s.mission_time_s / 60.0,
                s.refused_motions);
    for (const SummaryRoom& r : s.rooms) std::printf("space: %s, %zu images, %s\n", r.kind.c_str(), r.images, r.done_reason.c_str());
    for (const SessionDoor& d : s.doors) {
        std::printf("door: (%.2f, %.2f), %.2f m wide, %s\n", d.position.x(), d.position.y(), d.width_m,
                    d.used ? "used" : d.refused ? "refused" : "unused");
    }
    const std::size_t from = s.log.size() > 8 ? s.log.size() - 8 : 0;
    for (std::size_t k = from; k < s.log.size(); ++k) {
        const SummaryLogLine& l = s.log[k];
        std::printf("log %6.1f s %-14s %-9s %s\n", l.t_s, l.mode.c_str(), l.event.c_str(), l.text.c_str());
    }
}

// The session on the web station until Ctrl-C.
int serve_review(const ReviewArguments& args) {
    const WebServerOptions options = web_options(args.web, args.web_names);
    use_one_renderer_thread();
    SignalWatch signals;
    const std::filesystem::path folder = require_session(args.session, "SESSION");
    std::unique_ptr<ReviewBackend> backend;
    try {
        backend = std::make_unique<ReviewBackend>(folder);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    LiveViews views(*backend);
    std::unique_ptr<WebServer> server;
    try {
        server = std::make_unique<WebServer>(*backend, views, options);
    } catch (const std::runtime_error& e) {
        throw InputError(std::string("--web: ") + e.what());
    }
    std::printf("reviewing %s (%zu images) on the web station: %s\ntoken: %s\nuntil Ctrl-C\n", folder.c_str(),
                backend->snapshot()->images.size(), server->url().c_str(), server->token().c_str());
    std::fflush(stdout);
    signals.on_signal([&] { backend->shut_down(); });
    signals.wait();
    server->stop();
    views.stop();
    return kExitOk;
}

int run_review(const ReviewArguments& args) {
    if (!args.web.empty()) return serve_review(args);
    if (args.out.empty()) throw InputError("--out is required (or --web HOST:PORT to serve the session)");
    const auto [w, h] = parse_picture_size(args.size, "--size");
    // The views, checked before anything is written.
    std::vector<std::string> views;
    for (std::size_t from = 0; from <= args.views.size();) {
        const std::size_t comma = std::min(args.views.find(',', from), args.views.size());
        const std::string name = args.views.substr(from, comma - from);
        if (name != "ratings") {
            try {
                scan_view_index(name);
            } catch (const std::invalid_argument& e) {
                throw InputError(std::string("--views: ") + e.what() + " (or ratings)");
            }
        }
        views.push_back(name);
        from = comma + 1;
    }
    std::filesystem::path folder;
    const SessionContents session = open_session(args.session, "SESSION", &folder);
    const std::filesystem::path out = args.out;
    std::error_code ec;
    if (std::filesystem::exists(out)) {
        if (!std::filesystem::is_directory(out)) throw InputError("--out '" + args.out + "' is a file, not a folder");
        if (!std::filesystem::is_empty(out) && !args.force) {
            throw InputError("--out '" + args.out + "' is not empty (--force replaces the pictures in it)");
        }
    } else {
        check_output_path(out);
        if (!std::filesystem::create_directory(out, ec)) throw InputError("--out '" + args.out + "': cannot create it (" + ec.message() + ")");
    }
    int registered = 0;
    for (const auto& image : session.images) registered += image.pose.registered;
    std::printf("session %s: %zu images, %d registered\n", folder.c_str(), session.images.size(), registered);
    for (const auto& image : session.images) {
        if (!image.pose.registered) std::printf("  %s not registered: %s\n", image.pose.name.c_str(), image.pose.failure.c_str());
    }
    print_summary(folder / "summary.json");
    std::unique_ptr<OffscreenRenderer> renderer;
    try {
        renderer = std::make_unique<OffscreenRenderer>(w, h);
    } catch (const RenderError& e) {
        throw InputError(e.what());
    }
    for (const std::string& name : views) {
        // "ratings" is the top view with the rating heat map and the next view.
        ViewRequest request;
        request.view = name == "ratings" ? "top" : name, request.size = {w, h}, request.ratings = name == "ratings";
        RenderedView v;
        try {
            v = render_session_view(session, request, renderer.get());
        } catch (const std::invalid_argument& e) {
            throw InputError(std::string("--views: ") + e.what());
        }
        if (request.ratings) std::printf("next view: %s\n", v.next_view.c_str());
        std::string file = name;
        for (char& c : file) if (c == ':') c = '_';
        file += ".png";
        write_png(out / file, v.picture);
        std::printf("wrote %s\n", (out / file).string().c_str());
    }
    return kExitOk;
}

}  // namespace

void register_review_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ReviewArguments>();
    CLI::App* cmd = app.add_subcommand(
        "review", "Review a finished or partial session: what it holds, and its views (top, iso, grid, ratings) as PNGs");
    cmd->add_option("session", args->session, "Session folder")->required();
    cmd->add_option("--out", args->out, "Folder for the pictures (created; must be empty unless --force)");
    cmd->add_option("--web", args->web,
                    "Serve the session on the web station at HOST:PORT (e.g. 127.0.0.1:8080) until Ctrl-C, "
                    "instead of writing pictures");
    add_web_name_option(*cmd, args->web_names);
    cmd->add_option("--size", args->size, "Picture size WxH (default 1280x720)");
    cmd->add_option("--views", args->views,
                    "Comma-separated views to write, each as NAME.png: top, iso, grid, scan:N (as scan_N.png), "
                    "ratings (top with the rating heat map and the next view); default top,iso,grid,ratings");
    cmd->add_flag("--force", args->force, "Replace the pictures in a folder that is not empty");
    cmd->callback([&run, args] { run = [args] { return run_review(*args); }; });
}

}  // namespace nbv::station
