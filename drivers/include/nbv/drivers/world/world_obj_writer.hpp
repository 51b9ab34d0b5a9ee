#pragma once
// Writes a world as Wavefront OBJ + MTL with one PNG per textured material, in assimp's Y-up
// convention (our (x, y, z) is written as (x, z, -y)), so load_world() reads it back with the
// default options. Numbers are written with fixed precision: the same world gives the same bytes.
#include <filesystem>
#include <string>

#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::drivers {

/// Writes `<dir>/<name>.obj`, `<dir>/<name>.mtl` and `<dir>/<material>.png`; throws FileError.
void write_world_obj(const std::filesystem::path& dir, const std::string& name,
                     const WorldMesh& world);

}  // namespace nbv::drivers
