#include <gtest/gtest.h>

#include "nbv/engine/acquisition/colorize.hpp"
#include "nbv/engine/acquisition/triangulation.hpp"
#include "nbv/engine/robot_description.hpp"
#include "synthetic_scans.hpp"

namespace nbv {
namespace {

// The scanner looking at a wall 3 m ahead, with a 0.5 m panel 1 m in front of the scanner.
ScanMesh wall_with_panel() {
    auto scene = [](const Eigen::Vector3d& d) -> std::optional<double> {
        if (d.z() < 0.3) return std::nullopt;
        const Eigen::Vector3d at_panel = d * (1.0 / d.z());
        if (std::abs(at_panel.x()) < 0.25 && std::abs(at_panel.y()) < 0.25) return 1.0 / d.z();
        return 3.0 / d.z();
    };
    ScanMesh mesh = triangulate(PointGrid::from_image(testing::synthetic_image(scene)));
    mesh.remission.assign(mesh.size(), 0.4f);
    return mesh;
}

Eigen::Isometry3d camera_at(const Eigen::Vector3d& t_scanner) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = camera_axes_in_scanner();
    T.translation() = t_scanner;
    return T;
}

RgbImage uniform_image(const PinholeCamera& c, Rgb8 color) {
    RgbImage image{c.width_px, c.height_px, {}};
    for (int i = 0; i < c.width_px * c.height_px; ++i) image.rgb.insert(image.rgb.end(), color.begin(), color.end());
    return image;
}

TEST(Colorize, WithoutAnImageEverythingIsRemissionGrey) {
    ScanMesh mesh = wall_with_panel();
    colorize(mesh, RgbImage{}, PinholeCamera{}, camera_at({0.1, 0, 0}));
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        ASSERT_EQ(mesh.colors[v], remission_grey(0.4f));
        ASSERT_FALSE(mesh.has_camera_color[v]);
    }
}

TEST(Colorize, SeenPointsTakeThePixelColorUnseenStayGrey) {
    ScanMesh mesh = wall_with_panel();
    const PinholeCamera camera;
    colorize(mesh, uniform_image(camera, {200, 30, 10}), camera, camera_at({0.1, 0, 0}));
    int colored = 0;
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        if (mesh.has_camera_color[v]) {
            ++colored;
            ASSERT_EQ(mesh.colors[v], (Rgb8{200, 30, 10}));
        } else {
            ASSERT_EQ(mesh.colors[v], remission_grey(0.4f));
        }
    }
    EXPECT_GT(colored, 1000);
    EXPECT_LT(colored, static_cast<int>(mesh.size()));  // the wide scan sees more than the camera
}

TEST(Colorize, PointsHiddenFromTheCameraBehindNearerSurfacesAreNotColored) {
    const ScanMesh mesh = wall_with_panel();
    // A camera 0.6 m to the side (scanner y) sees the wall behind the panel from another angle:
    // wall points that the panel hides from it must not be colored.
    const Eigen::Isometry3d T_scanner_camera = camera_at({0.0, 0.6, 0.0});
    const auto visible = camera_visibility(mesh, PinholeCamera{}, T_scanner_camera);
    const Eigen::Vector3d c = T_scanner_camera.translation();
    int hidden_checked = 0;
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        const Eigen::Vector3d p = mesh.vertices[v].cast<double>();
        if (p.z() < 2.5) continue;  // wall points only
        // Where does the line from the camera to p cross the panel's plane z = 1?
        const Eigen::Vector3d q = c + (p - c) * ((1.0 - c.z()) / (p.z() - c.z()));
        const bool behind_panel = std::abs(q.x()) < 0.23 && std::abs(q.y()) < 0.23;
        if (!behind_panel) continue;
        ++hidden_checked;
        ASSERT_FALSE(visible[v]) << "wall point " << p.transpose() << " is behind the panel, q " << q.transpose() << " px " << (T_scanner_camera.inverse() * p).transpose();
    }
    EXPECT_GT(hidden_checked, 50);
}

}  // namespace
}  // namespace nbv
