#include "commands/render_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "render/gl_renderer.hpp"
#include "render/session_ratings.hpp"
#include "render/session_scene.hpp"
#include "session_dir.hpp"

namespace nbv::station {
namespace {

struct RenderArguments {
    std::string session, out, view = "iso", size = "1280x720", camera;
    bool overlay = false, points = false, ratings = false;
    double cut_height_m = default_view_options(true).cut_height_m;
    double cluster_cell_m = default_view_options(true).cluster_cell_m;
};

cv::Size parse_size(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w < 16 ||
        h < 16 || w > 8192 || h > 8192) {
        throw InputError("--size '" + text + "': expected WxH, each 16 to 8192 pixels (e.g. 1280x720)");
    }
    return {w, h};
}

int run_render(const RenderArguments& args) {
    const auto begin = std::chrono::steady_clock::now();
    const std::filesystem::path out = args.out;
    if (out.extension() != ".png") throw InputError("--out '" + args.out + "': render writes a .png file");
    check_output_path(out);
    const cv::Size size = parse_size(args.size);
    int scan_index = -1;
    if (args.view.rfind("scan:", 0) == 0) {
        try {
            std::size_t used = 0;
            scan_index = std::stoi(args.view.substr(5), &used);
            if (used != args.view.size() - 5 || scan_index < 0) throw std::invalid_argument("negative");
        } catch (const std::exception&) {
            throw InputError("--view '" + args.view + "': scan:N needs an image number N >= 0");
        }
    } else if (args.view != "top" && args.view != "iso" && args.view != "grid") {
        throw InputError("--view '" + args.view + "': expected top, iso, grid or scan:N");
    }
    std::vector<double> camera_numbers;
    if (!args.camera.empty()) camera_numbers = parse_number_list(args.camera, 9, "--camera (EYE,TARGET,UP: 9 numbers)");
    require_session(args.session, "SESSION");
    SessionContents session;
    try {
        session = load_session_contents(args.session);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    SessionSceneOptions options;
    options.grid_overlay = args.overlay;
    options.points = args.points;
    options.cluster_cell_m = args.cluster_cell_m;
    // Views from outside look into the rooms over walls cut at 1.9 m; a scanner's view sees all.
    if (args.view == "top" || args.view == "iso") options.cut_height_m = args.cut_height_m;
    cv::Mat picture;
    std::string how;
    if (args.view == "grid") {
        picture = grid_view(session, size, options);
        how = "2D grid view";
    } else {
        if (scan_index >= static_cast<int>(session.images.size())) {
            throw InputError("--view " + args.view + ": the session has " + std::to_string(session.images.size()) + " images");
        }
        Scene scene = session_scene(session, options);
        if (args.ratings) {
            const SessionRatings r = rate_session(session, options);
            add_rating_overlay(scene, r, options.floor_z_m);
            if (r.next_view) {
                std::printf("next view: (%.2f, %.2f) yaw %.0f deg: %s\n", r.next_view->goal.x_m, r.next_view->goal.y_m,
                            r.next_view->goal.yaw_rad * 180.0 / M_PI, r.next_view->reason.c_str());
            } else {
                std::printf("next view: none (%s)\n", r.why_none.c_str());
            }
        }
        const double aspect = static_cast<double>(size.width) / size.height;
        Camera camera = args.view == "top" ? top_camera(scene.bounds(), aspect)
                        : args.view == "iso" ? iso_camera(scene.bounds())
                                             : scan_camera(session.images[scan_index].pose.T_map_scan);
        if (!camera_numbers.empty()) {
            camera.eye = {camera_numbers[0], camera_numbers[1], camera_numbers[2]};
            camera.target = {camera_numbers[3], camera_numbers[4], camera_numbers[5]};
            camera.up = {camera_numbers[6], camera_numbers[7], camera_numbers[8]};
            if ((camera.target - camera.eye).norm() < 1e-6 || camera.up.norm() < 1e-6 ||
                (camera.target - camera.eye).normalized().cross(camera.up.normalized()).norm() < 1e-6) {
                throw InputError("--camera: EYE and TARGET must differ and UP must not point along the view");
            }
        }
        std::unique_ptr<OffscreenRenderer> renderer;
        try {
            renderer = std::make_unique<OffscreenRenderer>(size.width, size.height);
        } catch (const RenderError& e) {
            throw InputError(e.what());
        }
        renderer->set_scene(scene);
        picture = renderer->render(camera);
        how = std::to_string(scene.triangles()) + " triangles, " + renderer->description();
    }
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", picture, png)) throw InputError(out.string() + ": cannot encode the picture");
    try {
        drivers::write_file_atomically(out, std::string(png.begin(), png.end()));
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    std::printf("wrote %s: %s view, %dx%d, %zu images (%s), %.2f s\n", out.string().c_str(), args.view.c_str(),
                size.width, size.height, session.images.size(), how.c_str(), seconds);
    return kExitOk;
}

}  // namespace

void register_render_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<RenderArguments>();
    CLI::App* cmd = app.add_subcommand("render", "Render a session off-screen (EGL, no display needed) into a PNG");
    cmd->add_option("session", args->session, "Session folder (from explore or replay)")->required();
    cmd->add_option("--out", args->out, "Output picture (.png)")->required();
    cmd->add_option("--view", args->view,
                    "top (straight down, orthographic), iso (from the south-west, above), grid (the attributed "
                    "grid in 2D with a legend), scan:N (from image N's scanner pose); default iso");
    cmd->add_option("--size", args->size, "Picture size WxH in pixels (default 1280x720)");
    cmd->add_option("--camera", args->camera,
                    "Camera EYE,TARGET,UP as 9 comma-separated numbers, map frame, metres (replaces the view's "
                    "camera; perspective, 50 deg vertical field of view)");
    cmd->add_flag("--overlay", args->overlay, "Draw the attributed grid on the floor of the 3D views");
    cmd->add_flag("--points", args->points, "Draw the images as points instead of triangles");
    cmd->add_flag("--ratings", args->ratings,
                  "3D views: the next-view rating G of every candidate cell as a heat map (blue low, red high) "
                  "with arrows for the best orientations every 0.5 m, and the view the planner would take next "
                  "from the last pose (cyan, with its path); the next view is also printed");
    cmd->add_option("--cut", args->cut_height_m,
                    "top and iso views: leave out what is higher than this above the floor, metres, so that "
                    "the rooms show (default 1.9; 0 keeps the ceiling)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--merge", args->cluster_cell_m,
                    "Merge the images' triangles by vertex clustering in cubes of this side, metres (default "
                    "0.04: a whole building draws at interactive rates; 0: every triangle)")
        ->check(CLI::NonNegativeNumber);
    cmd->callback([&run, args] { run = [args] { return run_render(*args); }; });
}

}  // namespace nbv::station
