#include "commands/render_command.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "cli_support.hpp"
#include "commands/command_files.hpp"
#include "render/session_views.hpp"

namespace nbv::station {
namespace {

struct RenderArguments {
    std::string session, out, view = "iso", size = "1280x720", camera, orbit, pan;
    double zoom = 1.0;
    bool overlay = false, points = false, ratings = false, vertex_colors = false;
    double cut_height_m = default_view_options(true).cut_height_m;
    double cluster_cell_m = default_view_options(true).cluster_cell_m;
};

Camera parse_camera(const std::string& text) {
    const std::vector<double> n = parse_number_list(text, 9, "--camera (EYE,TARGET,UP: 9 numbers)");
    Camera camera;
    camera.eye = {n[0], n[1], n[2]}, camera.target = {n[3], n[4], n[5]}, camera.up = {n[6], n[7], n[8]};
    if ((camera.target - camera.eye).norm() < 1e-6 || camera.up.norm() < 1e-6 ||
        (camera.target - camera.eye).normalized().cross(camera.up.normalized()).norm() < 1e-6) {
        throw InputError("--camera: EYE and TARGET must differ and UP must not point along the view");
    }
    return camera;
}

int run_render(const RenderArguments& args) {
    const auto begin = std::chrono::steady_clock::now();
    const std::filesystem::path out = args.out;
    if (out.extension() != ".png") throw InputError("--out '" + args.out + "': render writes a .png file");
    check_output_path(out);
    ViewRequest request;
    request.view = args.view;
    const auto [width, height] = parse_picture_size(args.size, "--size");
    request.size = {width, height};
    request.overlay = args.overlay, request.points = args.points, request.ratings = args.ratings;
    request.textures = !args.vertex_colors;
    request.cut_height_m = args.cut_height_m, request.cluster_cell_m = args.cluster_cell_m;
    try {
        scan_view_index(args.view);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--") + e.what());
    }
    if (!args.camera.empty()) request.camera = parse_camera(args.camera);
    if (!args.orbit.empty()) {
        const std::vector<double> o = parse_number_list(args.orbit, 2, "--orbit (YAW,PITCH in degrees)");
        request.orbit_yaw_rad = o[0] * M_PI / 180.0, request.orbit_pitch_rad = o[1] * M_PI / 180.0;
    }
    if (!args.pan.empty()) {
        const std::vector<double> p = parse_number_list(args.pan, 2, "--pan (RIGHT,UP in metres)");
        request.pan_right_m = p[0], request.pan_up_m = p[1];
    }
    request.zoom = args.zoom;
    const SessionContents session = open_session(args.session, "SESSION");
    RenderedView view;
    try {
        view = render_session_view(session, request);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--") + e.what());
    } catch (const RenderError& e) {
        throw InputError(e.what());
    }
    if (args.ratings) std::printf("next view: %s\n", view.next_view.c_str());
    const cv::Mat& picture = view.picture;
    const std::string how = view.description;
    const cv::Size size = request.size;
    write_png(out, picture);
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
    cmd->add_option("--orbit", args->orbit,
                    "Then orbit the camera about its target: YAW,PITCH in degrees (yaw about the vertical)");
    cmd->add_option("--zoom", args->zoom, "Then zoom: a factor on the distance to the target (0.5 is twice as near)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--pan", args->pan, "Then pan the camera and its target: RIGHT,UP in metres, in the view");
    cmd->add_flag("--overlay", args->overlay, "Draw the attributed grid on the floor of the 3D views");
    cmd->add_flag("--points", args->points, "Draw the images as points instead of triangles");
    cmd->add_flag("--vertex-colors", args->vertex_colors,
                  "Colour every triangle by its corners' colours (one per depth-image point) instead of texturing "
                  "the triangles an image's camera picture shows whole with the picture (the default where the "
                  "session has pictures: images/NAME.jpg)");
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
