#include "render/session_views.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "render/session_ratings.hpp"

namespace nbv::station {

int scan_view_index(const std::string& view) {
    if (view.rfind("scan:", 0) == 0) {
        try {
            std::size_t used = 0;
            const int index = std::stoi(view.substr(5), &used);
            if (used == view.size() - 5 && index >= 0) return index;
        } catch (const std::exception&) {
        }
        throw std::invalid_argument("view '" + view + "': scan:N needs an image number N >= 0");
    }
    if (view != "top" && view != "iso" && view != "grid") {
        throw std::invalid_argument("view '" + view + "': expected top, iso, grid or scan:N");
    }
    return -1;
}

RenderedView render_session_view(const SessionContents& session, const ViewRequest& request,
                                 OffscreenRenderer* renderer) {
    const int scan_index = scan_view_index(request.view);
    SessionSceneOptions options;
    options.grid_overlay = request.overlay;
    options.points = request.points;
    options.textures = request.textures;
    options.cluster_cell_m = request.cluster_cell_m;
    // Views from outside look into the rooms over the cut walls; a scanner's view sees all.
    if (request.view == "top" || request.view == "iso") options.cut_height_m = request.cut_height_m;
    RenderedView out;
    if (scan_index >= static_cast<int>(session.images.size())) {
        throw std::invalid_argument("view " + request.view + ": the session has " + std::to_string(session.images.size()) + " images");
    }
    std::optional<SessionRatings> ratings;
    if (request.ratings) {
        const SessionRatings& r = ratings.emplace(rate_session(session, options));
        std::ostringstream text;
        text.precision(3);
        if (r.next_view) {
            text << "(" << r.next_view->goal.x_m << ", " << r.next_view->goal.y_m << ") yaw "
                 << std::lround(r.next_view->goal.yaw_rad * 180.0 / M_PI) << " deg: " << r.next_view->reason;
        } else {
            text << "none (" << r.why_none << ")";
        }
        out.next_view = text.str();
    }
    if (request.view == "grid") {
        out.picture = grid_view(session, request.size, ratings ? &*ratings : nullptr);
        out.description = "2D grid view";
        return out;
    }
    Scene scene = session_scene(session, options);
    if (ratings) add_rating_overlay(scene, *ratings, options.floor_z_m);
    const double aspect = static_cast<double>(request.size.width) / request.size.height;
    Camera camera = request.camera ? *request.camera
                          : request.view == "top" ? top_camera(scene.bounds(), aspect)
                          : request.view == "iso" ? iso_camera(scene.bounds())
                                                  : scan_camera(session.images[scan_index].pose.T_map_scan);
    if (request.orbit_yaw_rad != 0.0 || request.orbit_pitch_rad != 0.0) camera.orbit(request.orbit_yaw_rad, request.orbit_pitch_rad);
    camera.zoom(request.zoom);
    camera.pan(request.pan_right_m, request.pan_up_m);
    std::unique_ptr<OffscreenRenderer> own;
    if (!renderer) {
        own = std::make_unique<OffscreenRenderer>(request.size.width, request.size.height);
        renderer = own.get();
    } else if (renderer->width() != request.size.width || renderer->height() != request.size.height) {
        throw std::invalid_argument("render_session_view: the renderer's size is not the request's");
    }
    renderer->set_scene(scene);
    out.picture = renderer->render(camera);
    std::size_t textured = 0;
    for (const TexturedMesh& m : scene.textured) textured += m.triangles();
    out.description = std::to_string(scene.triangles()) + " triangles (" + std::to_string(textured) + " textured from " +
                      std::to_string(scene.textured.size()) + " pictures), " + renderer->description();
    return out;
}

}  // namespace nbv::station
