#include "test_worlds.hpp"

#include <fstream>
#include <sstream>
#include <unistd.h>

namespace nbv::testing {

using V3 = Eigen::Vector3f;

drivers::WorldMesh box_room(float x, float y, float h) {
    drivers::WorldMesh m;
    m.materials = {{"floor", {0.5f, 0.5f, 0.5f}, {}, {}},  {"ceiling", {0.9f, 0.9f, 0.9f}, {}, {}},
                   {"wall_south", {0.8f, 0.2f, 0.2f}, {}, {}}, {"wall_north", {0.2f, 0.8f, 0.2f}, {}, {}},
                   {"wall_west", {0.2f, 0.2f, 0.8f}, {}, {}}, {"wall_east", {0.8f, 0.8f, 0.2f}, {}, {}}};
    m.add_quad({0, 0, 0}, {x, 0, 0}, {x, y, 0}, {0, y, 0}, 0, 1.0f);
    m.add_quad({0, 0, h}, {0, y, h}, {x, y, h}, {x, 0, h}, 1, 1.0f);
    m.add_quad({0, 0, 0}, {0, 0, h}, {x, 0, h}, {x, 0, 0}, 2, 1.0f);
    m.add_quad({x, y, 0}, {x, y, h}, {0, y, h}, {0, y, 0}, 3, 1.0f);
    m.add_quad({0, y, 0}, {0, y, h}, {0, 0, h}, {0, 0, 0}, 4, 1.0f);
    m.add_quad({x, 0, 0}, {x, 0, h}, {x, y, h}, {x, y, 0}, 5, 1.0f);
    return m;
}

std::filesystem::path temp_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("nbv_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::filesystem::path shared_data_dir() { return NBV_SHARED_DATA_DIR; }
std::filesystem::path builtin_world() {
    return std::filesystem::path(NBV_ASSETS_DIR_FOR_TESTS) / "worlds" / "building.obj";
}

}  // namespace nbv::testing
