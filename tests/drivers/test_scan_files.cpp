// Our PLY and PCD writers, read back by PCL and assimp as independent oracles.
#include <gtest/gtest.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

ScanMesh two_triangles() {
    ScanMesh m;
    m.vertices = {{1, 0, 2}, {1, 1, 2}, {0, 1, 2}, {0, 0, 2}};
    m.normals.assign(4, Eigen::Vector3f(0, 0, -1));
    m.remission = {0.1f, 0.2f, 0.3f, 0.4f};
    m.colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}};
    m.has_camera_color.assign(4, 1);
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.cell = {0, 1, 2, 3};
    return m;
}

Eigen::Isometry3d shifted() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(10, 20, 30);
    return T;
}

TEST(ScanFiles, PcdIsReadByPclWithPositionsColorsAndIntensity) {
    const auto path = testing::temp_dir("pcd") / "scan.pcd";
    write_scan(path, two_triangles(), shifted());
    pcl::PointCloud<pcl::PointXYZRGBNormal> cloud;
    ASSERT_EQ(pcl::io::loadPCDFile(path.string(), cloud), 0);
    ASSERT_EQ(cloud.size(), 4u);
    EXPECT_FLOAT_EQ(cloud[0].x, 11.0f);
    EXPECT_FLOAT_EQ(cloud[0].z, 32.0f);
    EXPECT_EQ(cloud[0].r, 255);
    EXPECT_EQ(cloud[1].g, 255);
    EXPECT_EQ(cloud[3].b, 30);
    EXPECT_FLOAT_EQ(cloud[2].normal_z, -1.0f);
    pcl::PointCloud<pcl::PointXYZI> intensity;
    ASSERT_EQ(pcl::io::loadPCDFile(path.string(), intensity), 0);
    EXPECT_FLOAT_EQ(intensity[3].intensity, 0.4f);
}

TEST(ScanFiles, PlyIsReadByPclAndAssimpWithItsTriangles) {
    const auto path = testing::temp_dir("ply") / "scan.ply";
    write_scan(path, two_triangles(), Eigen::Isometry3d::Identity());
    pcl::PolygonMesh mesh;
    ASSERT_EQ(pcl::io::loadPLYFile(path.string(), mesh), 0);
    EXPECT_EQ(mesh.polygons.size(), 2u);
    EXPECT_EQ(mesh.cloud.width * mesh.cloud.height, 4u);
    const WorldMesh world = load_world(path, {UpAxis::Z, 1.0, false, {}});
    EXPECT_EQ(world.triangles.size(), 2u);
    EXPECT_NEAR(world.bounds().max().z(), 2.0f, 1e-6f);
}

TEST(ScanFiles, UnknownExtensionAndUnwritableFolderFailCleanly) {
    const auto dir = testing::temp_dir("bad_out");
    EXPECT_THROW(write_scan(dir / "scan.txt", two_triangles(), Eigen::Isometry3d::Identity()),
                 FileError);
    EXPECT_THROW(write_scan(dir / "missing" / "scan.ply", two_triangles(),
                            Eigen::Isometry3d::Identity()),
                 FileError);
    // A failed write leaves the old file as it was. (The temporary name is taken by a folder, so
    // the write fails even for root, who ignores permissions.)
    const auto target = dir / "keep.ply";
    write_file_atomically(target, "old content");
    std::filesystem::create_directory(dir / "keep.ply.partial");
    EXPECT_THROW(write_scan(target, two_triangles(), Eigen::Isometry3d::Identity()), FileError);
    EXPECT_EQ(testing::read_file(target), "old content");
}

}  // namespace
}  // namespace nbv::drivers
