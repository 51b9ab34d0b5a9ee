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

void add_box(drivers::WorldMesh& m, const V3& lo, const V3& hi, std::uint32_t mat) {
    const float a = lo.x(), b = lo.y(), c = lo.z(), d = hi.x(), e = hi.y(), f = hi.z();
    m.add_quad({a, b, c}, {d, b, c}, {d, b, f}, {a, b, f}, mat, 1.0f);
    m.add_quad({d, e, c}, {a, e, c}, {a, e, f}, {d, e, f}, mat, 1.0f);
    m.add_quad({a, e, c}, {a, b, c}, {a, b, f}, {a, e, f}, mat, 1.0f);
    m.add_quad({d, b, c}, {d, e, c}, {d, e, f}, {d, b, f}, mat, 1.0f);
    m.add_quad({a, b, f}, {d, b, f}, {d, e, f}, {a, e, f}, mat, 1.0f);
    m.add_quad({a, e, c}, {d, e, c}, {d, b, c}, {a, b, c}, mat, 1.0f);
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
