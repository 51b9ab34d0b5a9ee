// glTF and STL worlds: assimp writes the built-in building in those formats, our loader reads
// them back with the same geometry (glTF is Y up by its specification, like assimp's scenes).
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>

#include "nbv/drivers/world/world_loader.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

void export_builtin_as(const std::string& format_id, const std::filesystem::path& out) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(testing::builtin_world().string(), aiProcess_Triangulate);
    ASSERT_NE(scene, nullptr);
    Assimp::Exporter exporter;
    ASSERT_EQ(exporter.Export(scene, format_id, out.string()), AI_SUCCESS)
        << exporter.GetErrorString();
}

TEST(WorldFormats, GltfBinaryAndStlLoadWithTheSameBounds) {
    const auto dir = testing::temp_dir("formats");
    // The exported files refer to the textures beside them.
    for (const auto& entry : std::filesystem::directory_iterator(testing::builtin_world().parent_path())) {
        if (entry.path().extension() == ".png") {
            std::filesystem::copy_file(entry.path(), dir / entry.path().filename());
        }
    }
    const Eigen::AlignedBox3f expected = load_world(testing::builtin_world()).bounds();
    for (const auto& [format, name] : {std::pair{"glb2", "building.glb"}, {"stl", "building.stl"}}) {
        export_builtin_as(format, dir / name);
        const WorldMesh world = load_world(dir / name);
        EXPECT_LT((world.bounds().min() - expected.min()).norm(), 1e-3f) << name;
        EXPECT_LT((world.bounds().max() - expected.max()).norm(), 1e-3f) << name;
        EXPECT_GT(world.triangles.size(), 600u) << name;
    }
}

}  // namespace
}  // namespace nbv::drivers
