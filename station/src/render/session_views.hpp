#pragma once
// One named view of a session as a picture: "top", "iso", "grid" or "scan:N", with the
// options an operator chooses. Shared by `station render`, `station review` and the web station.
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "render/gl_renderer.hpp"
#include "render/session_scene.hpp"

namespace nbv::station {

struct ViewRequest {
    std::string view = "iso";       ///< top, iso, grid or scan:N
    cv::Size size{1280, 720};
    std::optional<Camera> camera;   ///< replaces the view's own camera (3D views)
    /// Then moved as an operator moves it: orbit about the target (yaw around Z, pitch), zoom
    /// (a factor on the distance, or the height of an orthographic view), pan (right, up; m).
    double orbit_yaw_rad = 0.0, orbit_pitch_rad = 0.0, zoom = 1.0, pan_right_m = 0.0, pan_up_m = 0.0;
    bool overlay = false;           ///< the grid on the floor
    bool points = false;            ///< points instead of triangles
    bool textures = true;           ///< the camera pictures on the triangles they show (false: vertex colours)
    bool ratings = false;           ///< the rating heat map and the next view
    double cut_height_m = default_view_options(true).cut_height_m;  ///< top and iso only
    double cluster_cell_m = default_view_options(true).cluster_cell_m;
};

struct RenderedView {
    cv::Mat picture;          ///< BGR
    std::string description;  ///< what was drawn and how (triangles, renderer)
    std::string next_view;    ///< with ratings: the next view and its reason, or why there is none
};

/// The image number of "scan:N", -1 for the other views; throws std::invalid_argument for an
/// unknown view or a malformed N.
int scan_view_index(const std::string& view);

/// Draws the view. 3D views use `renderer` when given (its size must be the request's), else
/// make one. Throws std::invalid_argument for a bad view or an image the session does not
/// have, RenderError when there is no EGL.
RenderedView render_session_view(const SessionContents& session, const ViewRequest& request,
                                 OffscreenRenderer* renderer = nullptr);

}  // namespace nbv::station
