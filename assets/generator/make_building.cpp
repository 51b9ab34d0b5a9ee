// Writes the built-in building (OBJ + MTL + PNG textures) into the folder given as argument.
#include <cstdio>
#include <exception>

#include "building_plan.hpp"
#include "nbv/drivers/world/world_obj_writer.hpp"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUTPUT_DIR\nwrites OUTPUT_DIR/building.obj, .mtl, *.png\n",
                     argv[0]);
        return 2;
    }
    try {
        const auto plan = nbv::assets::builtin_building_plan();
        nbv::drivers::write_world_obj(argv[1], "building", nbv::assets::make_builtin_building(plan));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    return 0;
}
