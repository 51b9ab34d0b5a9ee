// A plain corridor holds nothing along its axis: an image driven into it registers with that
// direction left to the odometry (2-3% of the distance). The mission then looks back from the
// same place at what the model holds the axis by (here the corridor's closed end) and moves the
// first image with that correction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/exploration/nbv_planner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

struct CorridorDrive {
    double odometry_error_m = 0.0;  ///< of the drive's end, along the corridor
    double image_error_m = 0.0;     ///< of the forward image's estimated robot position
    int left_to_odometry = 0;       ///< the forward image's unconstrained directions
    bool looked_back = false;
    std::size_t images = 0;
    int most_decimals = 0;          ///< of any number in the mission's log texts
    std::string most_decimals_text;
};

// The most digits after a decimal point in `text`'s numbers.
int most_decimals(const std::string& text) {
    int most = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '.' || i == 0 || !std::isdigit(static_cast<unsigned char>(text[i - 1]))) continue;
        int n = 0;
        while (i + 1 + n < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1 + n]))) ++n;
        most = std::max(most, n);
    }
    return most;
}

// From a ring at the corridor's closed west end, one view 4 m east, facing east.
CorridorDrive drive_into_the_corridor(bool look_back) {
    const drivers::WorldMesh world = testing::plain_corridor(16.0f);
    RobotDescription robot;
    drivers::SimulationConfig config;
    config.base.distance_noise_per_m = 0.03;
    config.seed = 5;
    drivers::SimulatedRobot sim{world, Pose2{1.5, 1.1, 0.0}, robot, config};
    NbvPlanner planner;
    MissionParams params;
    params.grid.floor_z_m = world.floor_z();
    robot.odometry.distance_sigma_per_m = config.base.distance_noise_per_m;
    params.look_back_where_unconstrained = look_back;
    Mission mission(sim.scanner(), sim.camera(), sim.base(), robot, planner, params);
    for (const ExplorationMode mode : {ExplorationMode::MakeFirstScan, ExplorationMode::FastRoomScan}) {
        const Proposal p = mission.propose();
        EXPECT_EQ(p.mode, mode) << p.reason;
        mission.execute(p);
    }
    Proposal view;
    view.kind = Proposal::Kind::Scan;
    view.goal = {5.5, 1.1, 0.0};
    view.scan_yaws_rad = {0.0};
    view.waypoints = {mission.pose().translation(), {5.5, 1.1}};
    const int forward = static_cast<int>(mission.map().size());
    const Outcome o = mission.execute(view);
    EXPECT_TRUE(o.completed) << o.failure;
    CorridorDrive d;
    d.images = mission.map().size() - static_cast<std::size_t>(forward);
    const MappedScan& s = mission.map().scan(forward);
    EXPECT_TRUE(s.registered) << s.failure;
    d.left_to_odometry = s.registration.degenerate_directions;
    d.odometry_error_m = sim.base().odometry().x_m - sim.true_pose().x_m;
    d.image_error_m = robot_pose_from_scan(s.T_map_scan, robot).x_m - sim.true_pose().x_m;
    for (const LogEntry& e : mission.log()) {
        if (most_decimals(e.text) > d.most_decimals) d.most_decimals = most_decimals(e.text), d.most_decimals_text = e.text;
    }
    d.looked_back = std::any_of(mission.log().begin(), mission.log().end(),
                                [](const LogEntry& e) { return e.event == MissionEvent::LookBack; });
    return d;
}

TEST(MissionLookBack, AnImageLeftAlongAPlainCorridorsAxisIsMovedByALookBack) {
    const CorridorDrive without = drive_into_the_corridor(false);
    std::printf("without a look back: odometry %+.3f m along the corridor, image %+.3f m (%d direction(s) left)\n",
                without.odometry_error_m, without.image_error_m, without.left_to_odometry);
    ASSERT_GT(std::abs(without.odometry_error_m), 0.04) << "this seed's drive should err along the corridor";
    EXPECT_GE(without.left_to_odometry, 1) << "nothing in the view holds the axis";
    EXPECT_NEAR(without.image_error_m, without.odometry_error_m, 0.02) << "the axis is the odometry's";
    EXPECT_FALSE(without.looked_back);
    EXPECT_EQ(without.images, 1u);

    const CorridorDrive with = drive_into_the_corridor(true);
    std::printf("with a look back: odometry %+.3f m, image %+.3f m\n", with.odometry_error_m, with.image_error_m);
    EXPECT_TRUE(with.looked_back);
    EXPECT_EQ(with.images, 2u) << "the view's image and the look back";
    EXPECT_LT(std::abs(with.image_error_m), 0.02);
    // Numbers for people, rounded to what they mean (issue 27): "corrected by 4.8 cm", not 4.75721.
    EXPECT_LE(with.most_decimals, 4) << with.most_decimals_text;
}

}  // namespace
}  // namespace nbv
