#pragma once
// A session's model as a mesh file: glTF 2 (.glb binary, .gltf with its buffer embedded), COLLADA (.dae)
// and binary STL through assimp, and Wavefront OBJ with its MTL and a texture (our writer, see
// mesh_export.cpp). Metres; axes as each format expects: glTF is Y up by its specification and
// OBJ and COLLADA are read Y up by most tools, so our Z-up map frame (x, y, z) is written as
// (x, z, -y) there; STL keeps Z up. Colors: vertex colors (glTF COLOR_0, COLLADA), the texture
// (OBJ: one texel per triangle); STL has none. The camera pictures' textures (session_model.hpp):
// embedded in glb and glTF, beside an OBJ.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/scene.hpp"

namespace nbv::station {

enum class MeshFormat { Glb, Gltf, Obj, Dae, Stl };

/// "glb", "gltf", "obj", "dae", "stl"; throws std::invalid_argument otherwise.
MeshFormat mesh_format_from_name(const std::string& name);
const char* mesh_format_extension(MeshFormat format);
/// Whether the format stores Y up (our Z becomes its Y).
bool mesh_format_is_y_up(MeshFormat format);

/// Writes `mesh`; throws std::runtime_error with assimp's message when it cannot. Atomic as
/// export_atomically is.
void export_mesh(const ColoredMesh& mesh, MeshFormat format, const std::filesystem::path& path);
/// With the textured meshes too: glb and glTF embed each picture (JPEG, its own unlit material,
/// TEXCOORD_0), OBJ writes each as NAME_IMAGE.jpg with its material in the MTL, COLLADA takes
/// the picture's colour at each corner and STL the triangles alone.
void export_mesh(const ColoredMesh& mesh, const std::vector<TexturedMesh>& textured, MeshFormat format, const std::filesystem::path& path);

/// Calls `write` with a path in a folder beside `path` (.NAME.partial), then renames what it
/// wrote there over the targets, the main file last (an OBJ's .mtl and .png before the .obj that
/// names them), and removes the folder. A run killed at any moment leaves the earlier export whole; the
/// folder it leaves is removed by the next run. Throws drivers::FileError when it cannot.
void export_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

}  // namespace nbv::station
