#include "test_worlds.hpp"

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <unistd.h>
#include <vector>

#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/engine/math/random.hpp"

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

drivers::WorldMesh plain_corridor(float length) { return box_room(length, 2.2f, 2.6f); }

drivers::WorldMesh two_rooms_with_door() {
    drivers::WorldMesh m = box_room(10.1f, 4.0f, 2.6f);
    const std::uint32_t wall = 4;
    m.add_box({5.0f, 0.0f, 0.0f}, {5.1f, 1.55f, 2.6f}, wall, 1.0f);
    m.add_box({5.0f, 2.45f, 0.0f}, {5.1f, 4.0f, 2.6f}, wall, 1.0f);
    m.add_box({5.0f, 1.55f, 2.0f}, {5.1f, 2.45f, 2.6f}, wall, 1.0f);
    return m;
}

drivers::WorldMesh repeated_corridor(float length, float period, std::uint64_t seed) {
    drivers::WorldMesh m;
    m.materials = {{"floor_remission0.4", {0.4f, 0.4f, 0.4f}, {}, 0.4f},
                   {"ceiling_remission0.8", {0.8f, 0.8f, 0.8f}, {}, 0.8f},
                   {"pillar_remission0.6", {0.6f, 0.6f, 0.6f}, {}, 0.6f},
                   {"dark_remission0.15", {0.15f, 0.15f, 0.15f}, {}, 0.15f},
                   {"bright_remission0.9", {0.9f, 0.9f, 0.9f}, {}, 0.9f},
                   {"red_remission0.5", {0.9f, 0.1f, 0.1f}, {}, 0.5f},
                   {"green_remission0.5", {0.1f, 0.8f, 0.1f}, {}, 0.5f},
                   {"blue_remission0.5", {0.1f, 0.2f, 0.9f}, {}, 0.5f}};
    const float w = 2.2f, h = 2.6f;
    m.add_quad({0, 0, 0}, {length, 0, 0}, {length, w, 0}, {0, w, 0}, 0, 1.0f);
    m.add_quad({0, 0, h}, {0, w, h}, {length, w, h}, {length, 0, h}, 1, 1.0f);
    Rng rng(seed);
    // North wall (y = w), facing -y: a barcode of remission stripes.
    for (float x = 0; x < length;) {
        const float x1 = std::min(length, x + static_cast<float>(rng.uniform(0.1, 0.6)));
        const std::uint32_t mat = rng.uniform() < 0.5 ? 3 : 4;
        m.add_quad({x1, w, 0}, {x1, w, h}, {x, w, h}, {x, w, 0}, mat, 1.0f);
        x = x1;
    }
    // South wall (y = 0), facing +y: stripes of colors with the same remission.
    for (float x = 0; x < length;) {
        const float x1 = std::min(length, x + static_cast<float>(rng.uniform(0.1, 0.6)));
        const std::uint32_t mat = 5 + static_cast<std::uint32_t>(rng.uniform() * 2.999);
        m.add_quad({x, 0, 0}, {x, 0, h}, {x1, 0, h}, {x1, 0, 0}, mat, 1.0f);
        x = x1;
    }
    for (float x = period / 2; x < length; x += period) {
        m.add_box({x - 0.15f, 0, 0}, {x + 0.15f, 0.3f, h}, 2, 1.0f);
        m.add_box({x - 0.15f, w - 0.3f, 0}, {x + 0.15f, w, h}, 2, 1.0f);
    }
    return m;
}

namespace {

// The test process's temporary folders, removed when it exits (kept with NBV_KEEP_TEST_DIRS set,
// to look at what a test wrote).
class TempDirs {
public:
    void add(const std::filesystem::path& dir) {
        const std::lock_guard<std::mutex> lock(mutex_);
        dirs_.push_back(dir);
    }
    ~TempDirs() {
        if (std::getenv("NBV_KEEP_TEST_DIRS") != nullptr) return;
        std::error_code ignored;
        for (const auto& dir : dirs_) std::filesystem::remove_all(dir, ignored);
    }

private:
    std::mutex mutex_;
    std::vector<std::filesystem::path> dirs_;
};

TempDirs& temp_dirs() {
    static TempDirs dirs;
    return dirs;
}

}  // namespace

std::filesystem::path temp_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("nbv_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    temp_dirs().add(dir);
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
std::filesystem::path two_rooms_world_file() {
    return std::filesystem::path(NBV_ASSETS_DIR_FOR_TESTS).parent_path() / "tests" / "data" / "worlds" / "two_rooms.obj";
}

RobotDescription rosete_robot() {
    return drivers::read_robot_file(std::filesystem::path(NBV_ASSETS_DIR_FOR_TESTS) / "robots" / "rosete-0.8m.yaml");
}

}  // namespace nbv::testing
