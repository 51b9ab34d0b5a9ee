#pragma once
// The pictures the web station serves, made once and shared by every viewer: the 3D view of the
// model (rendered with EGL on one thread that owns the GL context, JPEG-encoded, cached per
// camera and snapshot, so that ten viewers of one view cost one rendering per change), the
// attributed grid and the rating heat map as PNGs (cached per snapshot). Nothing is rendered
// while nobody watches.
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "web/station_backend.hpp"

namespace nbv::station {

/// Mesa's llvmpipe draws with as many threads as there are cores: the live views' share of the
/// time (LiveViewOptions::max_busy_share) would then be a share of every core. Keeps it to one
/// thread unless LP_NUM_THREADS is set; call it before the program starts any thread.
void use_one_renderer_thread();

/// A 3D view as the page asks for it: the iso view of the model, orbited about its target
/// (degrees), zoomed (a factor on the distance), panned across the view (centimetres to the
/// right and up), at a size in pixels.
struct LiveCamera {
    int yaw_deg = 0;
    int pitch_deg = 0;
    int zoom_percent = 100;
    int pan_right_cm = 0;
    int pan_up_cm = 0;
    int width_px = 960;
    int height_px = 540;
    auto operator<=>(const LiveCamera&) const = default;
};

struct LiveFrame {
    std::uint64_t version = 0;  ///< the snapshot's model_version it shows
    std::string jpeg;           ///< empty when it could not be rendered (see error)
    std::string error;
};

struct LiveViewOptions {
    double cluster_cell_m = 0.04;  ///< each image's triangles merged in cubes of this side
    double cut_height_m = 1.9;     ///< walls cut at this height above the floor (0: none)
    int jpeg_quality = 80;
    /// A view nobody asked for in this long is no longer rendered.
    std::chrono::milliseconds forget_after{5000};
    /// The rendering thread keeps to this share of the time (one CPU's worth at most): after
    /// work that took d it rests d (1 / share - 1) before the next. However many viewers and
    /// views there are, the exploration beside it slows by about this much at most; frames of
    /// many different views then come further apart.
    double max_busy_share = 0.15;
};

class LiveViews {
public:
    LiveViews(const StationBackend& backend, LiveViewOptions options = {});
    ~LiveViews();
    LiveViews(const LiveViews&) = delete;
    LiveViews& operator=(const LiveViews&) = delete;

    /// The view's latest frame; when it still shows model version `have`, waits up to `timeout` for a
    /// newer one (and then returns what there is, maybe null before the first rendering).
    std::shared_ptr<const LiveFrame> frame(const LiveCamera& camera, std::uint64_t have,
                                           std::chrono::milliseconds timeout);
    /// The attributed grid, one pixel per cell, north up (the geometry is in the state's "grid").
    std::string grid_png();
    /// The rating G of every candidate cell as a heat map over the same pixels (transparent where
    /// no view may stand), with the largest G. Both cached per model version.
    std::string ratings_png(double* best_rating = nullptr);
    /// Ends the rendering thread; frame() then returns at once.
    void stop();

private:
    void render_loop();

    const StationBackend& backend_;
    LiveViewOptions options_;

    std::mutex mutex_;
    std::condition_variable requested_, rendered_;
    struct Wanted {
        std::chrono::steady_clock::time_point last_asked;
        std::shared_ptr<const LiveFrame> frame;
        int waiting = 0;  ///< viewers in frame() now: the view is not forgotten under them
    };
    std::map<LiveCamera, Wanted> views_;
    bool stopping_ = false;
    std::thread thread_;

    std::mutex pictures_mutex_;
    std::uint64_t grid_version_ = 0, ratings_version_ = 0;
    std::string grid_png_, ratings_png_;
    double best_rating_ = 0.0;
};

}  // namespace nbv::station
