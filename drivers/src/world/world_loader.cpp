#include "nbv/drivers/world/world_loader.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

namespace nbv::drivers {
namespace {

cv::Mat load_embedded_texture(const aiTexture& texture) {
    if (texture.mHeight == 0) {  // compressed (PNG, JPEG) bytes
        const cv::Mat bytes(1, static_cast<int>(texture.mWidth), CV_8UC1,
                            const_cast<aiTexel*>(texture.pcData));
        return cv::imdecode(bytes, cv::IMREAD_COLOR);
    }
    cv::Mat bgr(static_cast<int>(texture.mHeight), static_cast<int>(texture.mWidth), CV_8UC3);
    for (int y = 0; y < bgr.rows; ++y) {
        for (int x = 0; x < bgr.cols; ++x) {
            const aiTexel& t = texture.pcData[y * bgr.cols + x];
            bgr.at<cv::Vec3b>(y, x) = {t.b, t.g, t.r};
        }
    }
    return bgr;
}

cv::Mat load_texture(const aiScene& scene, const aiMaterial& material,
                     const std::filesystem::path& model_dir) {
    aiString path;
    for (aiTextureType type : {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR}) {
        if (material.GetTexture(type, 0, &path) != AI_SUCCESS) continue;
        if (const aiTexture* embedded = scene.GetEmbeddedTexture(path.C_Str())) {
            cv::Mat image = load_embedded_texture(*embedded);
            if (image.empty()) {
                throw WorldError("embedded texture '" + std::string(path.C_Str()) +
                                 "' cannot be decoded");
            }
            return image;
        }
        const std::filesystem::path file = model_dir / path.C_Str();
        cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
        if (image.empty()) throw WorldError("texture '" + file.string() + "' cannot be read");
        return image;
    }
    return {};
}

Material convert_material(const aiScene& scene, const aiMaterial& source,
                          const std::filesystem::path& model_dir) {
    Material material;
    aiString name;
    if (source.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) material.name = name.C_Str();
    aiColor4D color;
    if (source.Get(AI_MATKEY_BASE_COLOR, color) == AI_SUCCESS ||
        source.Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS) {
        material.diffuse_rgb = {color.r, color.g, color.b};
    }
    material.texture_bgr = load_texture(scene, source, model_dir);
    if (!material.texture_bgr.empty() && material.diffuse_rgb.maxCoeff() < 1e-3f) {
        material.diffuse_rgb.setOnes();  // a textured material with a black factor means "texture"
    }
    material.named_remission = remission_from_material_name(material.name);
    return material;
}

Eigen::Vector3f to_world(const aiVector3D& v, const WorldOptions& options) {
    const Eigen::Vector3f p = options.up == UpAxis::Y ? Eigen::Vector3f(v.x, -v.z, v.y)
                                                      : Eigen::Vector3f(v.x, v.y, v.z);
    return p * static_cast<float>(options.scale);
}

void append_mesh(const aiMesh& source, const WorldOptions& options, std::uint32_t material_base,
                 WorldMesh& world) {
    const auto base = static_cast<std::uint32_t>(world.vertices.size());
    for (unsigned v = 0; v < source.mNumVertices; ++v) {
        world.vertices.push_back(to_world(source.mVertices[v], options));
    }
    const bool has_uv = source.HasTextureCoords(0);
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
        const aiFace& face = source.mFaces[f];
        if (face.mNumIndices != 3) continue;
        std::array<Eigen::Vector2f, 3> uv{};
        for (int k = 0; k < 3; ++k) {
            if (has_uv) {
                const aiVector3D& t = source.mTextureCoords[0][face.mIndices[k]];
                uv[k] = {t.x, t.y};
            }
        }
        world.triangles.push_back(
            {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
        world.corner_uv.push_back(uv);
        world.material_of_triangle.push_back(material_base + source.mMaterialIndex);
    }
}

FloorEstimate set_floor(const WorldMesh& world, const WorldOptions& options) {
    if (options.floor_z_m) return {static_cast<float>(*options.floor_z_m), FloorSource::Given};
    const FloorEstimate found = find_floor(world, options.start_xy);
    // A floor plan of walls only gets its added floor under the building.
    if (options.add_floor && found.source != FloorSource::UnderStart) {
        return {world.bounds().min().z(), FloorSource::LowestPoint};
    }
    return found;
}

}  // namespace

void add_floor_and_ceiling(WorldMesh& mesh, const WorldOptions& options, float margin_m) {
    if (!options.add_floor && !options.ceiling_m) return;
    const Eigen::AlignedBox3f box = mesh.bounds();
    const float x0 = box.min().x() - margin_m, x1 = box.max().x() + margin_m;
    const float y0 = box.min().y() - margin_m, y1 = box.max().y() + margin_m;
    const float floor_z = mesh.floor_z();
    if (options.add_floor) {
        mesh.materials.push_back({"added_floor", {0.55f, 0.5f, 0.45f}, {}, std::nullopt});
        const auto m = static_cast<std::uint32_t>(mesh.materials.size() - 1);
        mesh.add_quad({x0, y0, floor_z}, {x1, y0, floor_z}, {x1, y1, floor_z}, {x0, y1, floor_z}, m,
                      1.0f);
    }
    if (options.ceiling_m) {
        const float z = floor_z + static_cast<float>(*options.ceiling_m);
        mesh.materials.push_back({"added_ceiling", {0.9f, 0.9f, 0.88f}, {}, std::nullopt});
        const auto m = static_cast<std::uint32_t>(mesh.materials.size() - 1);
        mesh.add_quad({x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}, m, 1.0f);
    }
}

WorldMesh load_world(const std::filesystem::path& path, const WorldOptions& options, FloorEstimate* floor) {
    if (!(options.scale > 0.0)) throw WorldError("world scale must be positive");
    if (options.ceiling_m && !(*options.ceiling_m > 0.0)) {
        throw WorldError("ceiling height must be positive");
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw WorldError("world file '" + path.string() + "' does not exist");
    }
    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(
        path.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices |
                           aiProcess_SortByPType | aiProcess_JoinIdenticalVertices);
    if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
        throw WorldError("world file '" + path.string() +
                         "' cannot be read: " + importer.GetErrorString());
    }
    WorldMesh world;
    const std::filesystem::path dir = path.parent_path();
    for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
        try {
            world.materials.push_back(convert_material(*scene, *scene->mMaterials[m], dir));
        } catch (const WorldError& e) {
            throw WorldError("world file '" + path.string() + "': " + e.what());
        }
    }
    if (world.materials.empty()) world.materials.push_back({"default", {0.7f, 0.7f, 0.7f}, {}, {}});
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) append_mesh(*scene->mMeshes[i], options, 0, world);
    if (world.triangles.empty()) {
        throw WorldError("world file '" + path.string() + "' holds no triangles");
    }
    if (options.floor_z_m && !std::isfinite(*options.floor_z_m)) throw WorldError("floor height must be finite");
    const FloorEstimate found = set_floor(world, options);
    world.floor_z_m = found.z_m;
    if (floor != nullptr) *floor = found;
    add_floor_and_ceiling(world, options);
    return world;
}

}  // namespace nbv::drivers
