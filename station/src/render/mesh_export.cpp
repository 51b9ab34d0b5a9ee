#include "render/mesh_export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "nbv/drivers/io/scan_files.hpp"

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
        case MeshFormat::Obj: return "obj";  // not used: write_textured_obj
        case MeshFormat::Dae: return "collada";
        case MeshFormat::Stl: return "stlb";
    }
    return "";
}

std::string base64(const std::string& bytes) {
    static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t v = 0;
        for (std::size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[v >> (18 - 6 * k) & 63] : '=';
    }
    return out;
}

std::string file_bytes(const std::filesystem::path& path) {
    std::optional<std::string> bytes = drivers::read_optional_file(path);  // FileError where unreadable
    if (!bytes) throw std::runtime_error(path.string() + ": assimp wrote nothing there");
    return std::move(*bytes);
}

// Moves the buffers assimp wrote beside a .gltf into it as data URIs: the .gltf is then one file,
// replaced by one rename (with a separate .bin, an earlier .gltf could meet the new .bin between
// the two renames, and read as nothing: the export test's kills found that instant).
void embed_gltf_buffers(const std::filesystem::path& gltf) {
    nlohmann::json doc = nlohmann::json::parse(file_bytes(gltf));
    for (nlohmann::json& buffer : doc["buffers"]) {
        const std::string uri = buffer.value("uri", "");
        if (uri.empty() || uri.rfind("data:", 0) == 0) continue;
        const std::filesystem::path bin = gltf.parent_path() / uri;
        buffer["uri"] = "data:application/octet-stream;base64," + base64(file_bytes(bin));
        std::filesystem::remove(bin);
    }
    std::ofstream out(gltf, std::ios::binary | std::ios::trunc);
    out << doc.dump();
    if (!out.flush()) throw std::runtime_error(gltf.string() + ": cannot write the embedded buffers");
}

}  // namespace

namespace {

// OBJ with its MTL and a texture: each triangle's color (its corners' mean) is one texel of
// NAME.png, and all three corners of the triangle use that texel's centre, so any reader's
// filtering shows the color exactly. Positions are shared as OBJ allows (texture coordinates are
// indexed apart); assimp's OBJ writer would need a vertex per corner (three times the file).
void write_textured_obj(const ColoredMesh& mesh, const std::filesystem::path& path) {
    const std::size_t faces = mesh.indices.size() / 3;
    const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(faces)))));
    cv::Mat texture(side, side, CV_8UC3, cv::Scalar(128, 128, 128));
    const std::string stem = path.stem().string();
    std::ostringstream obj;
    obj << "# nbv-station model: metres, Y up (map x, z, -y); one texel per triangle in " << stem << ".png\n"
        << "mtllib " << stem << ".mtl\nusemtl model\n";
    char line[96];
    for (const Eigen::Vector3f& p : mesh.positions) {
        std::snprintf(line, sizeof line, "v %.4f %.4f %.4f\n", p.x(), p.z(), -p.y());
        obj << line;
    }
    for (std::size_t f = 0; f < faces; ++f) {
        const int x = static_cast<int>(f % side), y = static_cast<int>(f / side);
        const Eigen::Vector3f c = (mesh.colors[mesh.indices[3 * f]] + mesh.colors[mesh.indices[3 * f + 1]] +
                                   mesh.colors[mesh.indices[3 * f + 2]]) / 3.0f * 255.0f;
        texture.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(std::lround(c.z())), cv::saturate_cast<uchar>(std::lround(c.y())),
                                                cv::saturate_cast<uchar>(std::lround(c.x())));
        // OBJ's v runs up the picture: row y from the top is v = 1 - (y + 0.5) / side.
        std::snprintf(line, sizeof line, "vt %.7f %.7f\n", (x + 0.5) / side, 1.0 - (y + 0.5) / side);
        obj << line;
    }
    for (std::size_t f = 0; f < faces; ++f) {
        std::snprintf(line, sizeof line, "f %u/%zu %u/%zu %u/%zu\n", mesh.indices[3 * f] + 1, f + 1, mesh.indices[3 * f + 1] + 1,
                      f + 1, mesh.indices[3 * f + 2] + 1, f + 1);
        obj << line;
    }
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", texture, png)) throw std::runtime_error(path.string() + ": cannot encode the texture");
    const std::filesystem::path dir = path.parent_path();
    try {
        drivers::write_file_atomically(dir / (stem + ".png"), std::string(png.begin(), png.end()));
        drivers::write_file_atomically(dir / (stem + ".mtl"), "newmtl model\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd " +
                                                               stem + ".png\n");
        drivers::write_file_atomically(path, obj.str());
    } catch (const drivers::FileError& e) {
        throw std::runtime_error(e.what());
    }
}

}  // namespace

void export_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write) {
    namespace fs = std::filesystem;
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::string hidden = path.filename().string();
    hidden.insert(0, 1, '.').append(".partial");
    const fs::path scratch = dir / hidden;
    std::error_code ec;
    fs::remove_all(scratch, ec);  // what a killed run left
    if (!fs::create_directory(scratch, ec)) {
        throw drivers::FileError("cannot write '" + path.string() + "': cannot make '" + scratch.string() + "': " +
                                 (ec ? ec.message() : "it exists"));
    }
    try {
        write(scratch / path.filename());
        // The files beside the main one first (a glTF's .bin): the main file names them.
        std::vector<fs::path> written;
        for (const auto& entry : fs::directory_iterator(scratch)) written.push_back(entry.path());
        std::stable_partition(written.begin(), written.end(), [&](const fs::path& f) { return f.filename() != path.filename(); });
        for (const fs::path& f : written) {
            fs::rename(f, dir / f.filename(), ec);
            if (ec) throw drivers::FileError("cannot write '" + (dir / f.filename()).string() + "': " + ec.message());
        }
    } catch (...) {
        fs::remove_all(scratch, ec);
        throw;
    }
    fs::remove_all(scratch, ec);
}

void export_mesh(const ColoredMesh& mesh, MeshFormat format, const std::filesystem::path& path) {
    if (mesh.indices.empty()) throw std::runtime_error(path.string() + ": nothing to export (no triangles)");
    if (format == MeshFormat::Obj) {
        export_atomically(path, [&](const std::filesystem::path& to) { write_textured_obj(mesh, to); });
        return;
    }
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
    export_atomically(path, [&](const std::filesystem::path& to) {
        Assimp::Exporter exporter;
        if (exporter.Export(scene.get(), assimp_format_id(format), to.string()) != aiReturn_SUCCESS) {
            throw std::runtime_error(path.string() + ": assimp could not write it: " + exporter.GetErrorString());
        }
        if (format == MeshFormat::Gltf) embed_gltf_buffers(to);
    });
}

}  // namespace nbv::station
