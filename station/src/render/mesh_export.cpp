#include "render/mesh_export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <memory>

namespace nbv::station {

MeshFormat mesh_format_from_name(const std::string& name) {
    if (name == "glb") return MeshFormat::Glb;
    if (name == "gltf") return MeshFormat::Gltf;
    if (name == "obj") return MeshFormat::Obj;
    if (name == "dae") return MeshFormat::Dae;
    if (name == "stl") return MeshFormat::Stl;
    throw std::invalid_argument("unknown mesh format '" + name + "' (expected glb, gltf, obj, dae or stl)");
}

const char* mesh_format_extension(MeshFormat format) {
    switch (format) {
        case MeshFormat::Glb: return ".glb";
        case MeshFormat::Gltf: return ".gltf";
        case MeshFormat::Obj: return ".obj";
        case MeshFormat::Dae: return ".dae";
        case MeshFormat::Stl: return ".stl";
    }
    return "";
}

bool mesh_format_is_y_up(MeshFormat format) { return format != MeshFormat::Stl; }

namespace {

const char* assimp_format_id(MeshFormat format) {
    switch (format) {
        case MeshFormat::Glb: return "glb2";
        case MeshFormat::Gltf: return "gltf2";
        case MeshFormat::Obj: return "obj";
        case MeshFormat::Dae: return "collada";
        case MeshFormat::Stl: return "stlb";
    }
    return "";
}

}  // namespace

void export_mesh(const ColoredMesh& mesh, MeshFormat format, const std::filesystem::path& path) {
    if (mesh.indices.empty()) throw std::runtime_error(path.string() + ": nothing to export (no triangles)");
    // The scene owns what it points to: aiScene's destructor frees meshes, materials and nodes.
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = new aiNode("model");
    scene->mRootNode->mNumMeshes = 1;
    scene->mRootNode->mMeshes = new unsigned int[1]{0};
    scene->mNumMaterials = 1;
    scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
    aiString name("model");
    scene->mMaterials[0]->AddProperty(&name, AI_MATKEY_NAME);
    const aiColor4D white(1, 1, 1, 1);
    scene->mMaterials[0]->AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
    scene->mNumMeshes = 1;
    scene->mMeshes = new aiMesh*[1]{new aiMesh()};
    aiMesh* m = scene->mMeshes[0];
    m->mName = "model";
    m->mMaterialIndex = 0;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    const bool y_up = mesh_format_is_y_up(format);
    m->mNumVertices = static_cast<unsigned int>(mesh.positions.size());
    m->mVertices = new aiVector3D[m->mNumVertices];
    m->mColors[0] = new aiColor4D[m->mNumVertices];
    for (unsigned int i = 0; i < m->mNumVertices; ++i) {
        const Eigen::Vector3f& p = mesh.positions[i];
        m->mVertices[i] = y_up ? aiVector3D(p.x(), p.z(), -p.y()) : aiVector3D(p.x(), p.y(), p.z());
        const Eigen::Vector3f& c = mesh.colors[i];
        m->mColors[0][i] = aiColor4D(c.x(), c.y(), c.z(), 1.0f);
    }
    m->mNumFaces = static_cast<unsigned int>(mesh.indices.size() / 3);
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned int f = 0; f < m->mNumFaces; ++f) {
        m->mFaces[f].mNumIndices = 3;
        m->mFaces[f].mIndices = new unsigned int[3]{mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]};
    }
    Assimp::Exporter exporter;
    if (exporter.Export(scene.get(), assimp_format_id(format), path.string()) != aiReturn_SUCCESS) {
        throw std::runtime_error(path.string() + ": assimp could not write it: " + exporter.GetErrorString());
    }
}

}  // namespace nbv::station
