#include <gtest/gtest.h>

#include <cmath>

#include "nbv/engine/acquisition/triangulation.hpp"
#include "synthetic_scans.hpp"

namespace nbv {
namespace {

TEST(Triangulation, NeverBridgesADepthJump) {
    const PointGrid grid = PointGrid::from_image(testing::synthetic_image(testing::step_scene, 0.01, 21));
    const ScanMesh mesh = triangulate(grid);
    ASSERT_GT(mesh.triangles.size(), 10000u);
    for (const auto& t : mesh.triangles) {
        const bool near = mesh.vertices[t[0]].z() < 2.25f;
        ASSERT_EQ(mesh.vertices[t[1]].z() < 2.25f, near);
        ASSERT_EQ(mesh.vertices[t[2]].z() < 2.25f, near);
    }
}

TEST(Triangulation, ConnectsASmoothWallCompletely) {
    const PointGrid grid = PointGrid::from_image(testing::synthetic_image(
        [](const Eigen::Vector3d& d) { return testing::plane_range(d, Eigen::Vector3d::UnitZ(), 3.0); },
        0.01, 22));
    const ScanMesh mesh = triangulate(grid);
    EXPECT_EQ(mesh.size(), static_cast<std::size_t>(grid.count_valid()));
    // Every 2x2 block of the wall gives two triangles except near the cone's rim, where the
    // wall is seen so obliquely that neighbours differ by more than the threshold.
    int full_blocks = 0;
    for (int r = 0; r + 1 < grid.rows; ++r) {
        for (int c = 0; c + 1 < grid.cols; ++c) {
            full_blocks += grid.valid[grid.index(r, c)] && grid.valid[grid.index(r, c + 1)] &&
                           grid.valid[grid.index(r + 1, c)] && grid.valid[grid.index(r + 1, c + 1)];
        }
    }
    EXPECT_GT(mesh.triangles.size(), static_cast<std::size_t>(1.6 * full_blocks));
}

TEST(Triangulation, AVertexWithoutTrianglesGetsTheChosenNormal) {
    // A floor 0.85 m below the scanner out to the 8 m range: far out the beams graze it, the
    // range steps between neighbours pass the threshold and vertices stay unconnected. Unknown:
    // their normal is zero. The reversed beam (the default) lies 70-80 deg off the floor's there.
    const Eigen::Vector3d up = Eigen::Vector3d::UnitX();
    const PointGrid grid = PointGrid::from_image(testing::synthetic_image(
        [&](const Eigen::Vector3d& d) -> std::optional<double> {
            const auto t = testing::plane_range(d, -up, 0.85);
            if (!t || *t > 8.0) return std::nullopt;
            return t;
        }));
    for (const UnconnectedNormal choice : {UnconnectedNormal::Unknown, UnconnectedNormal::ReversedBeam}) {
        TriangulationParams params;
        params.unconnected_normal = choice;
        const ScanMesh mesh = triangulate(grid, params);
        std::vector<int> triangles_of(mesh.size(), 0);
        for (const auto& t : mesh.triangles) {
            for (std::uint32_t v : t) ++triangles_of[v];
        }
        int unconnected = 0;
        for (std::size_t v = 0; v < mesh.size(); ++v) {
            const Eigen::Vector3d n = mesh.normals[v].cast<double>();
            if (triangles_of[v] > 0) {
                ASSERT_NEAR(n.norm(), 1.0, 1e-4);
                ASSERT_GT(n.dot(up), 0.999) << "the floor's normal, up";
                continue;
            }
            ++unconnected;
            if (choice == UnconnectedNormal::Unknown) {
                ASSERT_TRUE(n.isZero()) << "vertex " << v << " at " << mesh.vertices[v].transpose();
            } else {
                ASSERT_TRUE(n.isApprox(-mesh.vertices[v].cast<double>().normalized(), 1e-5));
            }
        }
        EXPECT_GT(unconnected, 100) << "the far floor should leave vertices unconnected";
    }
}

TEST(Triangulation, NormalsAndWindingFaceTheScanner) {
    const PointGrid grid = PointGrid::from_image(testing::synthetic_image(
        [](const Eigen::Vector3d& d) -> std::optional<double> {
            if (d.z() < 0.5) return std::nullopt;
            return 3.0 / d.z();
        }));
    const ScanMesh mesh = triangulate(grid);
    for (std::size_t v = 0; v < mesh.size(); ++v) {
        ASSERT_NEAR(mesh.normals[v].norm(), 1.0f, 1e-4f);
        ASSERT_GT(-mesh.normals[v].z(), 0.999f) << "wall normal is -z, toward the scanner";
    }
    for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f& p = mesh.vertices[t[0]];
        const Eigen::Vector3f n = (mesh.vertices[t[1]] - p).cross(mesh.vertices[t[2]] - p);
        ASSERT_LT(n.dot(p), 0.0f);
    }
}

TEST(Triangulation, ThresholdGrowsWithRange) {
    const TriangulationParams params;
    EXPECT_LT(max_range_jump_m(1.0, params), max_range_jump_m(6.0, params));
    EXPECT_NEAR(max_range_jump_m(0.0, params), params.max_jump_m, 1e-12);
}

}  // namespace
}  // namespace nbv
