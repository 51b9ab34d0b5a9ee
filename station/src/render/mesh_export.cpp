#include "render/mesh_export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/pbrmaterial.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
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

std::string jpeg_of(const RgbImage& picture, const std::filesystem::path& path) {
    cv::Mat rgb(picture.height, picture.width, CV_8UC3, const_cast<std::uint8_t*>(picture.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<unsigned char> jpeg;
    if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 92})) throw std::runtime_error(path.string() + ": cannot encode a picture");
    return std::string(jpeg.begin(), jpeg.end());
}

// The textured meshes' part of an OBJ: each mesh its material (NAME_IMAGE, its picture beside
// the OBJ as NAME_IMAGE.jpg), positions and picture coordinates (OBJ's v runs up the picture).
void append_textured_obj(const std::vector<TexturedMesh>& textured, std::size_t positions_before, std::size_t uvs_before,
                         const std::string& stem, std::ostringstream& obj, std::ostringstream& mtl) {
    char line[128];
    for (const TexturedMesh& t : textured) {
        const std::string material = stem + "_" + t.name;
        mtl << "newmtl " << material << "\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd " << material << ".jpg\n";
        obj << "usemtl " << material << "\n";
        for (const Eigen::Vector3f& p : t.positions) {
            std::snprintf(line, sizeof line, "v %.4f %.4f %.4f\n", p.x(), p.z(), -p.y());
            obj << line;
        }
        for (const Eigen::Vector2f& uv : t.uvs) {
            std::snprintf(line, sizeof line, "vt %.6f %.6f\n", uv.x(), 1.0f - uv.y());
            obj << line;
        }
        for (std::size_t k = 0; k + 2 < t.indices.size(); k += 3) {
            const std::size_t a = t.indices[k] + 1, b = t.indices[k + 1] + 1, c = t.indices[k + 2] + 1;
            std::snprintf(line, sizeof line, "f %zu/%zu %zu/%zu %zu/%zu\n", positions_before + a, uvs_before + a, positions_before + b,
                          uvs_before + b, positions_before + c, uvs_before + c);
            obj << line;
        }
        positions_before += t.positions.size(), uvs_before += t.uvs.size();
    }
}

// OBJ with its MTL and a texture: each triangle's color (its corners' mean) is one texel of
// NAME.png, and all three corners of the triangle use that texel's centre, so any reader's
// filtering shows the color exactly. Positions are shared as OBJ allows (texture coordinates are
// indexed apart); assimp's OBJ writer would need a vertex per corner (three times the file).
// The textured meshes follow, each with its picture (append_textured_obj).
void write_textured_obj(const ColoredMesh& mesh, const std::vector<TexturedMesh>& textured, const std::filesystem::path& path) {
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
    std::ostringstream mtl;
    mtl << "newmtl model\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd " << stem << ".png\n";
    append_textured_obj(textured, mesh.positions.size(), faces, stem, obj, mtl);
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", texture, png)) throw std::runtime_error(path.string() + ": cannot encode the texture");
    const std::filesystem::path dir = path.parent_path();
    try {
        drivers::write_file_atomically(dir / (stem + ".png"), std::string(png.begin(), png.end()));
        for (const TexturedMesh& t : textured) drivers::write_file_atomically(dir / (stem + "_" + t.name + ".jpg"), jpeg_of(*t.texture, path));
        drivers::write_file_atomically(dir / (stem + ".mtl"), mtl.str());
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

namespace {

aiVector3D exported(const Eigen::Vector3f& p, bool y_up) { return y_up ? aiVector3D(p.x(), p.z(), -p.y()) : aiVector3D(p.x(), p.y(), p.z()); }

aiMesh* new_mesh(const std::string& name, unsigned int material, const std::vector<Eigen::Vector3f>& positions,
                 const std::vector<std::uint32_t>& indices, bool y_up) {
    auto* m = new aiMesh();
    m->mName = name;
    m->mMaterialIndex = material;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mNumVertices = static_cast<unsigned int>(positions.size());
    m->mVertices = new aiVector3D[m->mNumVertices];
    for (unsigned int i = 0; i < m->mNumVertices; ++i) m->mVertices[i] = exported(positions[i], y_up);
    m->mNumFaces = static_cast<unsigned int>(indices.size() / 3);
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned int f = 0; f < m->mNumFaces; ++f) {
        m->mFaces[f].mNumIndices = 3;
        m->mFaces[f].mIndices = new unsigned int[3]{indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]};
    }
    return m;
}

aiMaterial* new_material(const std::string& name, const std::string& texture) {
    auto* material = new aiMaterial();
    const aiString n(name);
    material->AddProperty(&n, AI_MATKEY_NAME);
    const aiColor4D white(1, 1, 1, 1);
    material->AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
    if (!texture.empty()) {
        const aiString t(texture);
        material->AddProperty(&t, AI_MATKEY_TEXTURE_DIFFUSE(0));
        const int unlit = 1;  // a picture holds its light (glTF: KHR_materials_unlit)
        material->AddProperty(&unlit, 1, AI_MATKEY_GLTF_UNLIT);
    }
    return material;
}

// A picture as an embedded, compressed texture (JPEG).
aiTexture* new_texture(const TexturedMesh& t, const std::filesystem::path& path) {
    const std::string jpeg = jpeg_of(*t.texture, path);
    auto* texture = new aiTexture();
    texture->mWidth = static_cast<unsigned int>(jpeg.size());
    texture->mHeight = 0;
    texture->pcData = new aiTexel[(jpeg.size() + sizeof(aiTexel) - 1) / sizeof(aiTexel)];
    std::memcpy(texture->pcData, jpeg.data(), jpeg.size());
    std::strcpy(texture->achFormatHint, "jpg");
    texture->mFilename = t.name + ".jpg";
    return texture;
}

// The picture's colour at each corner: for formats without our textures (COLLADA, STL).
std::vector<Eigen::Vector3f> picture_colors(const TexturedMesh& t) {
    std::vector<Eigen::Vector3f> colors;
    const RgbImage& p = *t.texture;
    for (const Eigen::Vector2f& uv : t.uvs) {
        const int x = std::clamp(static_cast<int>(uv.x() * p.width), 0, p.width - 1), y = std::clamp(static_cast<int>(uv.y() * p.height), 0, p.height - 1);
        const std::uint8_t* c = p.pixel(x, y);
        colors.emplace_back(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f);
    }
    return colors;
}

void set_colors(aiMesh* m, const std::vector<Eigen::Vector3f>& colors) {
    m->mColors[0] = new aiColor4D[m->mNumVertices];
    for (unsigned int i = 0; i < m->mNumVertices; ++i) m->mColors[0][i] = aiColor4D(colors[i].x(), colors[i].y(), colors[i].z(), 1.0f);
}

// The model as assimp's scene: mesh 0 the vertex-coloured triangles (material 0), then each
// textured mesh, in glTF with its picture embedded (its own material), else with the picture's
// colours at its corners.
std::unique_ptr<aiScene> assimp_scene(const ColoredMesh& mesh, const std::vector<TexturedMesh>& textured, MeshFormat format,
                                      const std::filesystem::path& path) {
    const bool y_up = mesh_format_is_y_up(format), embed = format == MeshFormat::Glb || format == MeshFormat::Gltf;
    // The scene owns what it points to: aiScene's destructor frees meshes, materials, textures and nodes.
    auto scene = std::make_unique<aiScene>();
    std::vector<aiMesh*> meshes;
    std::vector<aiMaterial*> materials{new_material("model", "")};
    std::vector<aiTexture*> textures;
    if (!mesh.indices.empty()) {
        meshes.push_back(new_mesh("model", 0, mesh.positions, mesh.indices, y_up));
        set_colors(meshes.back(), mesh.colors);
    }
    for (const TexturedMesh& t : textured) {
        aiMesh* m = new_mesh(t.name, embed ? static_cast<unsigned int>(materials.size()) : 0, t.positions, t.indices, y_up);
        if (embed) {
            materials.push_back(new_material(t.name, "*" + std::to_string(textures.size())));
            textures.push_back(new_texture(t, path));
            m->mNumUVComponents[0] = 2;
            m->mTextureCoords[0] = new aiVector3D[m->mNumVertices];
            for (unsigned int i = 0; i < m->mNumVertices; ++i) m->mTextureCoords[0][i] = aiVector3D(t.uvs[i].x(), 1.0f - t.uvs[i].y(), 0.0f);
        } else {
            set_colors(m, picture_colors(t));
        }
        meshes.push_back(m);
    }
    scene->mRootNode = new aiNode("model");
    scene->mRootNode->mNumMeshes = static_cast<unsigned int>(meshes.size());
    scene->mRootNode->mMeshes = new unsigned int[meshes.size()];
    for (unsigned int k = 0; k < meshes.size(); ++k) scene->mRootNode->mMeshes[k] = k;
    scene->mNumMeshes = static_cast<unsigned int>(meshes.size());
    scene->mMeshes = new aiMesh*[meshes.size()];
    std::copy(meshes.begin(), meshes.end(), scene->mMeshes);
    scene->mNumMaterials = static_cast<unsigned int>(materials.size());
    scene->mMaterials = new aiMaterial*[materials.size()];
    std::copy(materials.begin(), materials.end(), scene->mMaterials);
    if (!textures.empty()) {
        scene->mNumTextures = static_cast<unsigned int>(textures.size());
        scene->mTextures = new aiTexture*[textures.size()];
        std::copy(textures.begin(), textures.end(), scene->mTextures);
    }
    return scene;
}

}  // namespace

void export_mesh(const ColoredMesh& mesh, MeshFormat format, const std::filesystem::path& path) { export_mesh(mesh, {}, format, path); }

void export_mesh(const ColoredMesh& mesh, const std::vector<TexturedMesh>& textured, MeshFormat format, const std::filesystem::path& path) {
    std::size_t triangles = mesh.triangles();
    for (const TexturedMesh& t : textured) triangles += t.triangles();
    if (triangles == 0) throw std::runtime_error(path.string() + ": nothing to export (no triangles)");
    if (format == MeshFormat::Obj) {
        export_atomically(path, [&](const std::filesystem::path& to) { write_textured_obj(mesh, textured, to); });
        return;
    }
    const std::unique_ptr<aiScene> scene = assimp_scene(mesh, textured, format, path);
    export_atomically(path, [&](const std::filesystem::path& to) {
        Assimp::Exporter exporter;
        if (exporter.Export(scene.get(), assimp_format_id(format), to.string()) != aiReturn_SUCCESS) {
            throw std::runtime_error(path.string() + ": assimp could not write it: " + exporter.GetErrorString());
        }
        if (format == MeshFormat::Gltf) embed_gltf_buffers(to);
    });
}

}  // namespace nbv::station
