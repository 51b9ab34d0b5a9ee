// Writes a seeded random building (OBJ + MTL + PNG textures, Y up as assimp reads OBJ) and its
// facts (world.json: shape, floor, doors, spaces, the start pose in the world frame).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/world/world_obj_writer.hpp"
#include "random_building.hpp"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr,
                     "usage: %s SEED OUTPUT_DIR\n"
                     "writes OUTPUT_DIR/building.obj, .mtl, *.png and world.json (the seed's building;\n"
                     "the same seed gives the same files, byte for byte)\n",
                     argv[0]);
        return 2;
    }
    char* end = nullptr;
    const unsigned long long seed = std::strtoull(argv[1], &end, 10);
    if (end == argv[1] || *end != '\0') {
        std::fprintf(stderr, "error: SEED '%s' is not a non-negative integer\n", argv[1]);
        return 2;
    }
    try {
        const nbv::assets::RandomLayout layout = nbv::assets::make_random_layout(seed);
        nbv::drivers::write_world_obj(argv[2], "building", nbv::assets::make_random_building(layout));
        nbv::drivers::write_file_atomically(std::string(argv[2]) + "/world.json",
                                            nbv::assets::layout_facts(layout).dump(2) + "\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    return 0;
}
