#include "web/live_views.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "nbv/drivers/io/grid_files.hpp"
#include "render/gl_renderer.hpp"
#include "render/session_ratings.hpp"

namespace nbv::station {
namespace {

std::string encode(const std::string& ext, const cv::Mat& picture, const std::vector<int>& params = {}) {
    std::vector<unsigned char> bytes;
    cv::imencode(ext, picture, bytes, params);
    return {bytes.begin(), bytes.end()};
}

// One image's triangles merged in cubes of cell_m, in its own frame (done once per image).
drivers::RecordedScan decimated(const drivers::RecordedScan& scan, double cell_m) {
    ColoredMesh mesh;
    mesh.positions = scan.points;
    const bool has_colors = scan.colors.size() == scan.points.size();
    const bool has_remission = scan.remission.size() == scan.points.size();
    mesh.colors.reserve(scan.points.size());
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
        const Eigen::Vector3f c = has_colors      ? Eigen::Vector3f(Eigen::Vector3f(scan.colors[i][0], scan.colors[i][1], scan.colors[i][2]) / 255.0f)
                                  : has_remission ? Eigen::Vector3f(Eigen::Vector3f::Constant(scan.remission[i]))
                                                  : Eigen::Vector3f(Eigen::Vector3f::Constant(0.7f));
        mesh.colors.push_back(c);
    }
    for (const Eigen::Vector3i& t : scan.triangles) {
        mesh.indices.insert(mesh.indices.end(), {static_cast<std::uint32_t>(t.x()), static_cast<std::uint32_t>(t.y()),
                                                 static_cast<std::uint32_t>(t.z())});
    }
    if (cell_m > 0 && !mesh.indices.empty()) mesh = cluster_vertices(mesh, cell_m);
    drivers::RecordedScan out;
    out.name = scan.name;
    out.points = mesh.positions;
    for (const Eigen::Vector3f& c : mesh.colors) {
        const Eigen::Vector3f v = (c * 255.0f).cwiseMax(0.0f).cwiseMin(255.0f);
        out.colors.push_back({static_cast<std::uint8_t>(v.x()), static_cast<std::uint8_t>(v.y()), static_cast<std::uint8_t>(v.z())});
    }
    for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
        out.triangles.emplace_back(mesh.indices[k], mesh.indices[k + 1], mesh.indices[k + 2]);
    }
    return out;
}

// The robot where it is now: a cyan arrow and a ring of its footprint on the floor.
void add_robot_marker(Scene& scene, const Pose2& robot, double radius_m, float z) {
    LineSet marker;
    const Eigen::Vector3f color(0.1f, 0.95f, 0.95f);
    const Eigen::Vector3f p(static_cast<float>(robot.x_m), static_cast<float>(robot.y_m), z);
    const Eigen::Vector3f f(std::cos(static_cast<float>(robot.yaw_rad)), std::sin(static_cast<float>(robot.yaw_rad)), 0.0f);
    const Eigen::Vector3f l(-f.y(), f.x(), 0.0f);
    const Eigen::Vector3f tip = p + 0.7f * f;
    marker.add(p, tip, color);
    marker.add(tip, tip - 0.25f * f + 0.15f * l, color);
    marker.add(tip, tip - 0.25f * f - 0.15f * l, color);
    constexpr int kSides = 24;
    for (int k = 0; k < kSides; ++k) {
        const float a = 2.0f * static_cast<float>(M_PI) * k / kSides, b = 2.0f * static_cast<float>(M_PI) * (k + 1) / kSides;
        const float r = static_cast<float>(radius_m);
        marker.add(p + r * Eigen::Vector3f(std::cos(a), std::sin(a), 0), p + r * Eigen::Vector3f(std::cos(b), std::sin(b), 0), color);
    }
    scene.lines.push_back(std::move(marker));
}

}  // namespace

void use_one_renderer_thread() { setenv("LP_NUM_THREADS", "1", /*overwrite=*/0); }

LiveViews::LiveViews(const StationBackend& backend, LiveViewOptions options)
    : backend_(backend), options_(options), thread_([this] { render_loop(); }) {}

LiveViews::~LiveViews() { stop(); }

void LiveViews::stop() {
    {
        std::lock_guard lock(mutex_);
        if (stopping_ && !thread_.joinable()) return;
        stopping_ = true;
    }
    requested_.notify_all();
    rendered_.notify_all();
    if (thread_.joinable()) thread_.join();
}

std::shared_ptr<const LiveFrame> LiveViews::frame(const LiveCamera& camera, std::uint64_t have,
                                                  std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    Wanted& wanted = views_[camera];
    wanted.last_asked = std::chrono::steady_clock::now();
    const auto fresh = [&] { return stopping_ || (wanted.frame && wanted.frame->version != have); };
    if (!fresh()) {
        // Held while waiting: a wait longer than forget_after (a first frame of a large model on
        // a slow renderer) would otherwise see its view erased under it (ASan: use after free).
        ++wanted.waiting;
        requested_.notify_all();
        rendered_.wait_for(lock, timeout, fresh);
        --wanted.waiting;
        wanted.last_asked = std::chrono::steady_clock::now();
    }
    return wanted.frame;
}

void LiveViews::render_loop() {
    // The GL context lives on this thread; one renderer per size asked for.
    std::map<std::pair<int, int>, std::unique_ptr<OffscreenRenderer>> renderers;
    std::map<std::pair<int, int>, std::uint64_t> uploaded;  // the snapshot each renderer holds
    std::map<const drivers::RecordedScan*, std::pair<std::shared_ptr<const drivers::RecordedScan>, drivers::RecordedScan>> merged;
    std::string no_renderer;
    std::uint64_t scene_version = 0;
    Scene scene;
    for (;;) {
        const std::shared_ptr<const StationSnapshot> snap = backend_.snapshot();
        // The views someone still watches whose frame is older than the snapshot.
        std::vector<LiveCamera> stale;
        {
            std::unique_lock lock(mutex_);
            if (stopping_) return;
            const auto now = std::chrono::steady_clock::now();
            for (auto it = views_.begin(); it != views_.end();) {
                if (it->second.waiting == 0 && now - it->second.last_asked > options_.forget_after) {
                    it = views_.erase(it);
                    continue;
                }
                if (!it->second.frame || it->second.frame->version != snap->model_version) stale.push_back(it->first);
                ++it;
            }
            if (stale.empty()) {
                // Asleep until a viewer asks or the snapshot may have changed.
                requested_.wait_for(lock, std::chrono::milliseconds(100));
                continue;
            }
        }
        const auto work_began = std::chrono::steady_clock::now();
        if (scene_version != snap->model_version) {
            SessionContents contents;
            for (const SnapshotImage& image : snap->images) {
                auto found = merged.find(image.scan.get());
                if (found == merged.end()) {
                    found = merged.emplace(image.scan.get(), std::pair{image.scan, decimated(*image.scan, options_.cluster_cell_m)}).first;
                }
                contents.images.push_back({{image.name, image.T_map_scan, image.registered, {}}, found->second.second});
            }
            contents.doors = snap->doors;
            contents.robot = snap->robot_description;
            contents.paths = snap->paths;
            SessionSceneOptions scene_options;
            scene_options.floor_z_m = snap->grid.config().floor_z_m;
            scene_options.cut_height_m = options_.cut_height_m;
            scene = session_scene(contents, scene_options);
            if (!snap->images.empty()) add_robot_marker(scene, snap->robot, snap->grid.config().robot_radius_m, static_cast<float>(scene_options.floor_z_m) + 0.05f);
            scene_version = snap->model_version;
        }
        for (const LiveCamera& camera : stale) {
            auto frame = std::make_shared<LiveFrame>();
            frame->version = snap->model_version;
            const std::pair<int, int> size{camera.width_px, camera.height_px};
            try {
                if (!no_renderer.empty()) throw RenderError(no_renderer);
                auto& renderer = renderers[size];
                if (!renderer) renderer = std::make_unique<OffscreenRenderer>(size.first, size.second);
                if (uploaded[size] != snap->model_version) renderer->set_scene(scene), uploaded[size] = snap->model_version;
                Camera view = iso_camera(scene.bounds());
                view.orbit(camera.yaw_deg * M_PI / 180.0, camera.pitch_deg * M_PI / 180.0);
                view.zoom(camera.zoom_percent / 100.0);
                view.pan(camera.pan_right_cm / 100.0, camera.pan_up_cm / 100.0);
                const cv::Mat picture = scene.bounds().isEmpty() ? cv::Mat(size.second, size.first, CV_8UC3, cv::Scalar(38, 33, 31))
                                                                 : renderer->render(view);
                frame->jpeg = encode(".jpg", picture, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
            } catch (const RenderError& e) {
                if (no_renderer.empty()) spdlog::warn("the live 3D view is off: {}", e.what());
                no_renderer = e.what();
                frame->error = e.what();
            }
            {
                std::lock_guard lock(mutex_);
                auto it = views_.find(camera);
                if (it != views_.end()) it->second.frame = std::move(frame);
            }
            rendered_.notify_all();
        }
        // Rest in proportion to the work, so that the exploration keeps the machine.
        const auto busy = std::chrono::steady_clock::now() - work_began;
        const double share = std::clamp(options_.max_busy_share, 0.01, 1.0);
        std::unique_lock lock(mutex_);
        requested_.wait_for(lock, std::chrono::duration_cast<std::chrono::nanoseconds>(busy * (1.0 / share - 1.0)),
                            [&] { return stopping_; });
    }
}

std::string LiveViews::grid_png() {
    const std::shared_ptr<const StationSnapshot> snap = backend_.snapshot();
    std::lock_guard lock(pictures_mutex_);
    if (grid_version_ != snap->model_version || grid_png_.empty()) {
        // Before the first image the grid has no cells: one unknown pixel.
        const bool empty = snap->grid.cols() == 0 || snap->grid.rows() == 0;
        grid_png_ = encode(".png", empty ? cv::Mat(1, 1, CV_8UC3, cv::Scalar(128, 128, 128)) : drivers::grid_attribute_image(snap->grid, 1));
        grid_version_ = snap->model_version;
    }
    return grid_png_;
}

std::string LiveViews::ratings_png(double* best_rating) {
    const std::shared_ptr<const StationSnapshot> snap = backend_.snapshot();
    std::lock_guard lock(pictures_mutex_);
    if (ratings_version_ != snap->model_version || ratings_png_.empty()) {
        const AttributedGrid& grid = snap->grid;
        cv::Mat heat(std::max(1, grid.rows()), std::max(1, grid.cols()), CV_8UC4, cv::Scalar(0, 0, 0, 0));
        best_rating_ = 0.0;
        if (grid.cols() > 0 && grid.rows() > 0) {
            const ViewRatings r = rate_views(grid, rating_params_for(snap->state.value("mode", std::string())));
            for (float g : r.rating) best_rating_ = std::max(best_rating_, static_cast<double>(g));
            for (int row = 0; row < r.rows && best_rating_ > 0; ++row) {
                for (int col = 0; col < r.cols; ++col) {
                    const float g = r.at(col, row);
                    if (g < 0) continue;
                    const Eigen::Vector3f c = heat_color(g / best_rating_) * 255.0f;
                    heat.at<cv::Vec4b>(grid.rows() - 1 - row, col) = {static_cast<std::uint8_t>(c.z()), static_cast<std::uint8_t>(c.y()),
                                                                      static_cast<std::uint8_t>(c.x()), 200};
                }
            }
        }
        ratings_png_ = encode(".png", heat);
        ratings_version_ = snap->model_version;
    }
    if (best_rating) *best_rating = best_rating_;
    return ratings_png_;
}

}  // namespace nbv::station
