#include "world_options.hpp"

#include <spdlog/spdlog.h>

#include "cli_support.hpp"

namespace nbv::station {

void add_world_options(CLI::App& command, WorldArguments& args) {
    command.add_option("--world", args.path,
                       "World mesh (OBJ+MTL, DAE, glTF/GLB, PLY, STL), metres; default: the "
                       "built-in building");
    command.add_option("--up", args.up,
                       "Up axis of the file after import: y (assimp's convention, default) or z "
                       "(the file is already Z up)")
        ->check(CLI::IsMember({"y", "z"}));
    command.add_option("--scale", args.scale, "Scale factor applied to the world (default 1)")
        ->check(CLI::PositiveNumber);
    command.add_flag("--add-floor", args.add_floor,
                     "Add a floor plane under the building (for meshes with walls only)");
    command.add_option("--ceiling", args.ceiling_m,
                       "Add a ceiling this many metres above the floor")
        ->check(CLI::PositiveNumber);
    command.add_option("--floor-z", args.floor_z_m,
                       "Height of the floor the robot stands on (m, after --up and --scale); default: found "
                       "under the start (the lowest horizontal surface with room above it), else the "
                       "largest horizontal surface near the lowest level. --add-floor and --ceiling use it");
}

drivers::WorldMesh load_world_from(const WorldArguments& args) {
    drivers::WorldOptions options;
    options.up = args.up == "z" ? drivers::UpAxis::Z : drivers::UpAxis::Y;
    options.scale = args.scale;
    options.add_floor = args.add_floor;
    options.ceiling_m = args.ceiling_m;
    options.floor_z_m = args.floor_z_m;
    options.start_xy = args.start_xy;
    const std::filesystem::path path =
        args.path.empty() ? builtin_world_path() : std::filesystem::path(args.path);
    try {
        drivers::FloorEstimate floor;
        drivers::WorldMesh world = drivers::load_world(path, options, &floor);
        const auto box = world.bounds();
        spdlog::info("world '{}': {} triangles, {} materials, bounds x [{:.2f}, {:.2f}] y [{:.2f}, "
                     "{:.2f}] z [{:.2f}, {:.2f}] m",
                     path.string(), world.triangles.size(), world.materials.size(), box.min().x(),
                     box.max().x(), box.min().y(), box.max().y(), box.min().z(), box.max().z());
        spdlog::info("floor at z = {:.3f} m ({}; --floor-z to set it)", floor.z_m, drivers::to_string(floor.source));
        return world;
    } catch (const drivers::WorldError& e) {
        throw InputError(e.what());
    }
}

}  // namespace nbv::station
