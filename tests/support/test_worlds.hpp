#pragma once
// Small worlds built in memory for tests, and helpers shared by the test files.
#include <filesystem>
#include <string>

#include "nbv/drivers/world/world_mesh.hpp"
#include "nbv/engine/robot_description.hpp"

namespace nbv::testing {

/// A closed box room [0, size_x] x [0, size_y] x [0, height], faces inward, one material per wall
/// (colors differ so camera tests can tell them apart).
drivers::WorldMesh box_room(float size_x = 6.0f, float size_y = 5.0f, float height = 2.6f);

/// A corridor along x, [0, length] x [0, 2.2] x [0, 2.6], whose geometry repeats: identical
/// pillars (0.3 x 0.3 m) on both walls every `pillar_period_m`. The north wall carries a
/// "barcode" of stripes of random widths with named remission 0.15 or 0.9 (unique along x, seen
/// by the laser); the south wall stripes of random widths and colors of equal remission 0.5
/// (seen only by the camera). Ends open (beyond the scanner's range for a long corridor).
drivers::WorldMesh repeated_corridor(float length_m = 30.0f, float pillar_period_m = 1.0f,
                                     std::uint64_t seed = 7);

/// A plain corridor [0, length] x [0, 2.2] x [0, 2.6]: a box_room, one material per wall and
/// nothing along it, closed at both ends (the east end beyond the scanner's range from the west
/// half of a long one).
drivers::WorldMesh plain_corridor(float length_m = 16.0f);

/// Two box rooms side by side, [0, 5] and [5.1, 10.1] x [0, 4] x [0, 2.6], joined by a door
/// 0.9 m wide and 2.0 m high in the 0.1 m wall between them (centred at y = 2).
drivers::WorldMesh two_rooms_with_door();
/// A fresh folder for this test process, removed when the process exits (kept where the
/// environment sets NBV_KEEP_TEST_DIRS).
std::filesystem::path temp_dir(const std::string& name);

std::string read_file(const std::filesystem::path& path);

/// ../shared/data, the project's real test data.
std::filesystem::path shared_data_dir();
std::filesystem::path builtin_world();
/// tests/data/worlds/two_rooms.obj: two rooms joined by a door as a world file (Y up), for stations run as processes.
std::filesystem::path two_rooms_world_file();

/// The paper's 0.8 m platform, from its shipped file (assets/robots/rosete-0.8m.yaml): for tests
/// whose geometry is laid out around that footprint (2 cm to spare in a door).
RobotDescription rosete_robot();

}  // namespace nbv::testing
