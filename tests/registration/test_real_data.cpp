// Registration of real recorded scans from ../shared/data (see its README): PCL's bunny pair,
// the PCL tutorial's two room scans and the 3DTK corridor.
#include <gtest/gtest.h>

#include <cstdio>

#include "cloud_metrics.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/point_normals.hpp"
#include "nbv/engine/registration/scan_map.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

SurfelCloud surfels_of(const drivers::RecordedScan& scan, double normal_radius_m) {
    NormalEstimationParams p;
    p.radius_m = normal_radius_m;
    return surfels_from_points(scan.points, scan.normals, scan.remission, {}, Eigen::Vector3f::Zero(), p);
}

double rotation_deg(const Eigen::Isometry3d& T) {
    return rad_to_deg(Eigen::AngleAxisd(T.linear()).angle());
}

TEST(RealData, BunnyPairMatchesPclsExpectedTransform) {
    // PCL's test IterativeClosestPoint: point-to-point, correspondences within 5 cm, no robust
    // kernel, source bun0 onto target bun4, from the identity.
    const auto dir = testing::shared_data_dir() / "pcl_bunny";
    const SurfelCloud target = surfels_of(drivers::read_pcd(dir / "bun4.pcd"), 0.025);
    const SurfelCloud source = surfels_of(drivers::read_pcd(dir / "bun0.pcd"), 0.025);
    IcpParams p;
    p.metric = IcpMetric::PointToPoint;
    p.voxel_sizes_m = {0.001};  // every point its own surfel
    p.search_radius_factor = 50;  // 5 cm
    p.kernel_scale_voxels = 0;
    p.max_iterations_per_level = 200;
    p.converged_translation_m = 1e-7, p.converged_rotation_rad = 1e-7;
    p.inlier_distance_m = 0.01;
    const IcpResult r = register_icp(target, source, Eigen::Isometry3d::Identity(), p);
    ASSERT_TRUE(r.accepted()) << r.failure;
    Eigen::Matrix4d expected;
    expected << 0.8806, 0.03648, -0.4724, 0.03453,  //
        -0.02354, 0.9992, 0.03326, -0.001519,       //
        0.4732, -0.01817, 0.8808, 0.04116,          //
        0, 0, 0, 1;
    const Eigen::Matrix4d got = r.T_target_source.matrix();
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) {
            const double tol = (row == 0 && col == 1) ? 1e-2 : 1e-3;
            EXPECT_NEAR(got(row, col), expected(row, col), tol) << "entry " << row << "," << col;
        }
    }
}

TEST(RealData, RoomScansAlignFromTheTutorialsGuess) {
    const auto dir = testing::shared_data_dir() / "pcl_room";
    const SurfelCloud target = surfels_of(drivers::read_pcd(dir / "room_scan1.pcd"), 0.15);
    const SurfelCloud source = surfels_of(drivers::read_pcd(dir / "room_scan2.pcd"), 0.15);
    Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
    guess.linear() = Eigen::AngleAxisd(0.6931, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    guess.translation() = Eigen::Vector3d(1.79387, 0.720047, 0);
    const IcpResult r = register_icp(target, source, guess, IcpParams{});
    ASSERT_TRUE(r.accepted()) << r.failure;
    const auto before = testing::share_near_surface(target, source, guess, 0.05, 0.5);
    const auto after = testing::share_near_surface(target, source, r.T_target_source, 0.05, 0.5);
    std::printf("room: share of overlapping source points within 5 cm of the target surface: "
                "guess %.3f, registered %.3f; correction %.3f m %.3f deg\n",
                before.share(), after.share(),
                (guess.inverse() * r.T_target_source).translation().norm(),
                rotation_deg(guess.inverse() * r.T_target_source));
    EXPECT_GT(after.share(), 0.8);
    EXPECT_GT(after.share(), before.share());
}

TEST(RealData, CorridorRegistersWithSmallCorrectionsAndNoDoubledWalls) {
    const auto dir = testing::shared_data_dir() / "3dtk_corridor";
    // Default options: the old SICK scanner leaves about 3 cm RMS between real scans, which the
    // acceptance weighs against the noise it measures in the scans themselves.
    const ScanMapParams params;
    ScanMap map(params);
    std::vector<drivers::RecordedScan> scans;
    for (const char* name : {"scan000.3d", "scan001.3d", "scan002.3d"}) {
        scans.push_back(drivers::read_3dtk_scan(dir / name));
        ASSERT_TRUE(scans.back().T_map_scan.has_value());
        const std::size_t i = scans.size() - 1;
        const Eigen::Isometry3d guess =
            i == 0 ? *scans[0].T_map_scan
                   : map.scan(static_cast<int>(i) - 1).T_map_scan * scans[i - 1].T_map_scan->inverse() *
                         *scans[i].T_map_scan;
        map.add_scan(scans.back().name, surfels_of(scans.back(), 0.15), guess);
        EXPECT_TRUE(map.scan(static_cast<int>(i)).registered) << map.scan(static_cast<int>(i)).failure;
    }
    for (int i = 1; i < 3; ++i) {
        const Eigen::Isometry3d correction = scans[i].T_map_scan->inverse() * map.scan(i).T_map_scan;
        std::printf("corridor %s: correction of the recorded pose %.2f cm, %.2f deg\n",
                    scans[i].name.c_str(), 100 * correction.translation().norm(), rotation_deg(correction));
        EXPECT_LT(correction.translation().norm(), 0.06);
        // The README expects under 1 deg; scan002 needs 2.4 deg (a pitch the recorded pose lacks
        // and the floor agrees with, see docs/REGISTRATION.md).
        EXPECT_LT(rotation_deg(correction), 2.5);
        // No doubled walls: the surfaces of neighbouring scans coincide.
        const MappedScan& a = map.scan(i - 1);
        const MappedScan& b = map.scan(i);
        auto share = testing::share_near_surface(
            a.cloud, b.cloud, a.T_map_scan.inverse() * b.T_map_scan, 0.05, 0.3);
        auto share_recorded = testing::share_near_surface(
            a.cloud, b.cloud, scans[i - 1].T_map_scan->inverse() * *scans[i].T_map_scan, 0.05, 0.3);
        std::printf("  within 5 cm of %s's surface: %.3f registered, %.3f at the recorded poses; "
                    "median distance %.2f cm registered, %.2f cm recorded\n",
                    a.name.c_str(), share.share(), share_recorded.share(), 100 * share.median_m(),
                    100 * share_recorded.median_m());
        EXPECT_GT(share.share(), 0.85);
        EXPECT_LT(share.median_m(), 0.015);
        EXPECT_LT(share.median_m(), share_recorded.median_m());
        // The floor (and ceiling) on its own, where a wrong pitch shows: the recorded poses leave
        // it doubled by about 3 cm (and so does PCL GICP from them, real_data_peer_benchmarks).
        const auto floor_median = [&](const Eigen::Isometry3d& T) {
            const SurfelCloud part = testing::surfaces_of_kind(b.cloud, T, testing::SurfaceKind::FloorAndCeiling);
            return testing::share_near_surface(a.cloud, part, T, 0.05, 0.3).median_m();
        };
        const double floor_registered = floor_median(a.T_map_scan.inverse() * b.T_map_scan);
        const double floor_recorded = floor_median(scans[i - 1].T_map_scan->inverse() * *scans[i].T_map_scan);
        std::printf("  floor and ceiling: median distance %.2f cm registered, %.2f cm recorded\n",
                    100 * floor_registered, 100 * floor_recorded);
        EXPECT_LT(floor_registered, 0.022);
        EXPECT_LT(floor_registered, 0.75 * floor_recorded);
    }
}

}  // namespace
}  // namespace nbv
