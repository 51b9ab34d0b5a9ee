#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/drivers/world/world_obj_writer.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

void expect_box(const Eigen::AlignedBox3f& box, Eigen::Vector3f min, Eigen::Vector3f max,
                float tolerance) {
    EXPECT_TRUE(box.min().isApprox(min, 0) || (box.min() - min).cwiseAbs().maxCoeff() < tolerance)
        << "min " << box.min().transpose() << " expected " << min.transpose();
    EXPECT_LT((box.max() - max).cwiseAbs().maxCoeff(), tolerance)
        << "max " << box.max().transpose() << " expected " << max.transpose();
}

TEST(WorldLoader, BuiltinBuildingIsZUpInMetresWithTextures) {
    const WorldMesh world = load_world(testing::builtin_world());
    expect_box(world.bounds(), {-0.1f, -5.2f, 0.0f}, {14.1f, 7.2f, 2.6f}, 1e-3f);
    int textured = 0;
    for (const Material& m : world.materials) textured += !m.texture_bgr.empty();
    EXPECT_GE(textured, 5);
    EXPECT_EQ(world.corner_uv.size(), world.triangles.size());
}

TEST(WorldLoader, UpZKeepsTheFilesAxes) {
    WorldOptions options;
    options.up = UpAxis::Z;
    const WorldMesh world = load_world(testing::builtin_world(), options);
    // The OBJ is Y up: read as Z up, its height lies along y and its depth along -z.
    expect_box(world.bounds(), {-0.1f, 0.0f, -7.2f}, {14.1f, 2.6f, 5.2f}, 1e-3f);
}

TEST(WorldLoader, ScaleMultipliesCoordinates) {
    WorldOptions options;
    options.scale = 2.0;
    const WorldMesh world = load_world(testing::builtin_world(), options);
    expect_box(world.bounds(), {-0.2f, -10.4f, 0.0f}, {28.2f, 14.4f, 5.2f}, 2e-3f);
}

TEST(WorldLoader, ColladaUnitAndUpAxisTagsAreApplied) {
    // Freiburg 52: inches, Z_UP; about 28 x 14 m of walls, 2.6 m high.
    const auto path = testing::shared_data_dir() / "worlds" / "Freiburg52.dae";
    const WorldMesh world = load_world(path);
    const Eigen::Vector3f size = world.bounds().sizes();
    EXPECT_NEAR(size.z(), 2.6f, 0.05f);
    EXPECT_NEAR(std::max(size.x(), size.y()), 28.0f, 2.0f);
    EXPECT_NEAR(std::min(size.x(), size.y()), 14.0f, 2.0f);
}

TEST(WorldLoader, AddFloorAndCeilingToAFloorPlan) {
    const auto path = testing::shared_data_dir() / "worlds" / "Freiburg52.dae";
    const WorldMesh walls = load_world(path);
    WorldOptions options;
    options.add_floor = true;
    options.ceiling_m = 3.0;
    const WorldMesh world = load_world(path, options);
    EXPECT_EQ(world.triangles.size(), walls.triangles.size() + 4);
    EXPECT_NEAR(world.bounds().min().z(), walls.bounds().min().z(), 1e-5f);
    EXPECT_NEAR(world.bounds().max().z(), walls.bounds().min().z() + 3.0f, 1e-5f);
    // The floor reaches beyond the walls.
    EXPECT_LT(world.bounds().min().x(), walls.bounds().min().x());
}

TEST(WorldLoader, ObjRoundTripKeepsGeometryAndMaterials) {
    const auto dir = testing::temp_dir("obj_roundtrip");
    const WorldMesh room = testing::box_room(4, 3, 2.5);
    write_world_obj(dir, "room", room);
    const WorldMesh loaded = load_world(dir / "room.obj");
    EXPECT_EQ(loaded.triangles.size(), room.triangles.size());
    expect_box(loaded.bounds(), {0, 0, 0}, {4, 3, 2.5}, 1e-3f);
    // assimp adds a default material to OBJ files; ours are all there by name.
    for (const Material& m : room.materials) {
        const auto found = std::find_if(loaded.materials.begin(), loaded.materials.end(),
                                        [&](const Material& l) { return l.name == m.name; });
        ASSERT_NE(found, loaded.materials.end()) << m.name;
        EXPECT_TRUE(found->diffuse_rgb.isApprox(m.diffuse_rgb, 1e-3f)) << m.name;
    }
}

TEST(MaterialRemission, NamedValueWinsOverLuminance) {
    EXPECT_FLOAT_EQ(*remission_from_material_name("whiteboard_remission0.85"), 0.85f);
    EXPECT_FLOAT_EQ(*remission_from_material_name("remission.3_glass"), 0.3f);
    EXPECT_FALSE(remission_from_material_name("wall_white").has_value());
    EXPECT_FALSE(remission_from_material_name("remission1.5").has_value());  // out of [0, 1]
    Material m{"paint", {1.0f, 0.0f, 0.0f}, {}, std::nullopt};
    EXPECT_NEAR(m.remission_at({0, 0}), 0.2126f, 1e-6f);
    m.named_remission = 0.6f;
    EXPECT_FLOAT_EQ(m.remission_at({0, 0}), 0.6f);
}

TEST(MaterialRemission, TexturePatternShowsInRemission) {
    Material m{"checker", {1, 1, 1}, cv::Mat(2, 2, CV_8UC3, cv::Scalar(0, 0, 0)), std::nullopt};
    m.texture_bgr.at<cv::Vec3b>(0, 0) = {255, 255, 255};
    m.texture_bgr.at<cv::Vec3b>(1, 1) = {255, 255, 255};
    // Texel centres: (0.25, 0.75) is the top-left texel (white), (0.75, 0.75) top-right (black).
    EXPECT_NEAR(m.remission_at({0.25f, 0.75f}), 1.0f, 1e-5f);
    EXPECT_NEAR(m.remission_at({0.75f, 0.75f}), 0.0f, 1e-5f);
}

TEST(WorldLoaderErrors, MissingCorruptAndEmptyFilesNameTheFile) {
    const auto dir = testing::temp_dir("bad_worlds");
    auto expect_error = [](const std::filesystem::path& p, const std::string& part) {
        try {
            load_world(p);
            FAIL() << "no error for " << p;
        } catch (const WorldError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find(p.filename().string()), std::string::npos) << message;
            EXPECT_NE(message.find(part), std::string::npos) << message;
        }
    };
    expect_error(dir / "missing.obj", "does not exist");
    std::ofstream(dir / "garbage.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n";
    expect_error(dir / "garbage.ply", "cannot be read");
    std::ofstream(dir / "empty.obj") << "# nothing here\n";
    expect_error(dir / "empty.obj", "");
    std::ofstream(dir / "notamesh.dae") << "this is not xml";
    expect_error(dir / "notamesh.dae", "cannot be read");
    EXPECT_THROW(load_world(testing::builtin_world(), {UpAxis::Y, -1.0, false, {}}), WorldError);
}

}  // namespace
}  // namespace nbv::drivers
