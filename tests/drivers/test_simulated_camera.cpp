#include <gtest/gtest.h>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

TEST(SimulatedCamera, ShowsTheColorOfTheWallItFaces) {
    const WorldMesh room = testing::box_room();
    const RobotDescription robot;
    SimulatedRobot sim(room, {3, 2.5, 0}, robot);  // facing +x: the east wall (0.8, 0.8, 0.2)
    const RgbImage image = sim.camera().capture();
    ASSERT_EQ(image.width, robot.camera.width_px);
    ASSERT_EQ(image.height, robot.camera.height_px);
    const std::uint8_t* centre = image.pixel(image.width / 2, image.height / 2);
    // Head-on the shading is 1: the pixel is the material's color, up to noise.
    EXPECT_NEAR(centre[0], 0.8 * 255, 8);
    EXPECT_NEAR(centre[1], 0.8 * 255, 8);
    EXPECT_NEAR(centre[2], 0.2 * 255, 8);
    // Turned to the north wall (0.2, 0.8, 0.2) the picture changes accordingly.
    sim.base().rotate(deg_to_rad(90));
    const RgbImage north = sim.camera().capture();
    const std::uint8_t* c = north.pixel(north.width / 2, north.height / 2);
    EXPECT_NEAR(c[0], 0.2 * 255, 8);
    EXPECT_NEAR(c[1], 0.8 * 255, 8);
}

TEST(SimulatedCamera, SameSeedSameImage) {
    const WorldMesh room = testing::box_room();
    SimulatedRobot a(room, {3, 2.5, 0.3}, RobotDescription{});
    SimulatedRobot b(room, {3, 2.5, 0.3}, RobotDescription{});
    EXPECT_EQ(a.camera().capture().rgb, b.camera().capture().rgb);
}

TEST(SimulatedCamera, TexturesAppearInTheImage) {
    const WorldMesh building = load_world(testing::builtin_world());
    SimulatedRobot sim(building, {1.6, 4.1, deg_to_rad(180)}, RobotDescription{});  // the poster
    const RgbImage image = sim.camera().capture();
    int dark = 0, bright = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
        const int sum = image.rgb[i] + image.rgb[i + 1] + image.rgb[i + 2];
        dark += sum < 100, bright += sum > 600;
    }
    EXPECT_GT(dark, 2000);    // the poster's black squares
    EXPECT_GT(bright, 2000);  // and its white ones
}

}  // namespace
}  // namespace nbv::drivers
