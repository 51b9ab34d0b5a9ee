#include <gtest/gtest.h>

#include "nbv/engine/acquisition/camera_texture.hpp"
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

TEST(CameraTexture, EachSeenCornerTakesItsPixelAndEachWholeTriangleItsTexelDensity) {
    const ScanMesh mesh = wall_with_panel();
    const PinholeCamera camera;
    const Eigen::Isometry3d T_scanner_camera = camera_at({0.1, 0, 0});
    const CameraTexture texture = camera_texture(mesh, camera, T_scanner_camera);
    ASSERT_EQ(texture.uv.size(), mesh.size());
    ASSERT_EQ(texture.density_px_per_m.size(), mesh.triangles.size());
    const auto visible = camera_visibility(mesh, camera, T_scanner_camera);
    int panel = 0, wall = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& corners = mesh.triangles[t];
        const bool seen = visible[corners[0]] && visible[corners[1]] && visible[corners[2]];
        ASSERT_EQ(texture.textured(t), seen) << "triangle " << t;
        if (!seen) continue;
        for (const std::uint32_t v : corners) {
            const auto px = camera.project(T_scanner_camera.inverse() * mesh.vertices[v].cast<double>());
            ASSERT_TRUE(px);
            ASSERT_NEAR(texture.uv[v].x() * camera.width_px - 0.5, px->x(), 1e-3);
            ASSERT_NEAR(texture.uv[v].y() * camera.height_px - 0.5, px->y(), 1e-3);
        }
        // The panel (1 m) and the wall (3 m) face the camera's axis: at the centroid p (camera
        // frame) the picture has fx * cos / |p| = fx * z / |p|^2 pixels per metre.
        const Eigen::Vector3f za(mesh.vertices[corners[0]].z(), mesh.vertices[corners[1]].z(), mesh.vertices[corners[2]].z());
        if (za.maxCoeff() - za.minCoeff() > 0.01f) continue;  // across the panel's edge
        const Eigen::Vector3d p = T_scanner_camera.inverse() * ((mesh.vertices[corners[0]] + mesh.vertices[corners[1]] + mesh.vertices[corners[2]]) / 3.0f).cast<double>();
        const double expected = camera.fx_px * p.z() / p.squaredNorm();
        ASSERT_NEAR(texture.density_px_per_m[t], expected, 0.02 * expected) << "triangle " << t;
        ++(za.x() < 1.5f ? panel : wall);
    }
    EXPECT_GT(panel, 500);
    EXPECT_GT(wall, 1000);
    EXPECT_GE(texture.textured_count(), static_cast<std::size_t>(panel + wall));
    EXPECT_LT(texture.textured_count(), mesh.triangles.size());  // the wide scan sees more than the camera
}

TEST(CameraTexture, ATriangleSeenFromBehindOrWithACornerHiddenIsNotTextured) {
    ScanMesh mesh = wall_with_panel();
    // Every triangle turned around: the camera beside the scanner sees their backs.
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    EXPECT_EQ(camera_texture(mesh, PinholeCamera{}, camera_at({0.1, 0, 0})).textured_count(), 0u);
    // From 0.6 m to the side the panel hides part of the wall: those triangles stay untextured.
    const ScanMesh front = wall_with_panel();
    const Eigen::Isometry3d side = camera_at({0.0, 0.6, 0.0});
    const auto visible = camera_visibility(front, PinholeCamera{}, side);
    const CameraTexture texture = camera_texture(front, PinholeCamera{}, side);
    int hidden = 0;
    for (std::size_t t = 0; t < front.triangles.size(); ++t) {
        const auto& c = front.triangles[t];
        if (visible[c[0]] && visible[c[1]] && visible[c[2]]) continue;
        ++hidden;
        ASSERT_FALSE(texture.textured(t));
    }
    EXPECT_GT(hidden, 100);
}

}  // namespace
}  // namespace nbv
