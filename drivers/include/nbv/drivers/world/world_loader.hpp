#pragma once
// Loading a world from any mesh assimp reads (OBJ+MTL, DAE, glTF/GLB, PLY, STL).
//
// Axes: after assimp's import a scene is taken as Y up, assimp's own convention (assimp applies
// COLLADA's <up_axis> and <unit> tags; glTF is Y up by its specification), and turned to our
// Z up by (x, y, z) -> (x, -z, y). `up = Z` skips that turn for files that are already Z up, as
// many OBJ floor plans are. Then `scale` is applied (for files not in metres).
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "nbv/drivers/world/floor.hpp"
#include "nbv/drivers/world/world_mesh.hpp"

namespace nbv::drivers {

enum class UpAxis { Y, Z };

struct WorldOptions {
    UpAxis up = UpAxis::Y;
    double scale = 1.0;
    bool add_floor = false;             ///< a floor plane under the whole building
    std::optional<double> ceiling_m;    ///< a ceiling this far above the floor
    std::optional<double> floor_z_m;    ///< the floor's height; unset: found (floor.hpp)
    std::optional<Eigen::Vector2d> start_xy;  ///< where the robot starts: the floor is found under it
};

/// A world file that cannot be used; the message names the file and the problem.
class WorldError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Loads the mesh, sets its floor (given, else found under the start, else the largest level;
/// with add_floor and no floor under the start, the lowest point) and adds what options ask for.
/// `floor`, where given, receives the floor and how it was found.
WorldMesh load_world(const std::filesystem::path& path, const WorldOptions& options = {},
                     FloorEstimate* floor = nullptr);

/// Adds the floor and ceiling planes that `options` asks for, over the mesh's bounds plus margin.
void add_floor_and_ceiling(WorldMesh& mesh, const WorldOptions& options, float margin_m = 0.5f);

}  // namespace nbv::drivers
