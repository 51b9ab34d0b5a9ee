// Sessions as bags: `station explore --ros --record BAG` records what the mission received from
// the robot (here `station sim-robot --ros`, another process) and which lines each image took;
// `station replay BAG --format rosbag` builds the same images from it (coloured by the same
// pictures) and registers them again.
// The same from the bag's tf instead of its joint states, and a mission on an assembler's sweeps.
// A file that is not a bag is refused by name.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "nbv/drivers/io/session_files.hpp"
#include "nbv/engine/math/angles.hpp"
#include "ros_master.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;

/// How far a replay's images are from the mission's: point for point in the scanner's frame,
/// colour for colour, and the registered poses.
struct ReplayDifference {
    double point_m = 0.0, pose_m = 0.0, pose_deg = 0.0;
    int color = 0;
};

ReplayDifference difference(const std::vector<drivers::SessionImage>& live, const std::vector<drivers::SessionImage>& again) {
    ReplayDifference d;
    EXPECT_EQ(again.size(), live.size());
    for (std::size_t i = 0; i < live.size() && i < again.size(); ++i) {
        EXPECT_EQ(again[i].pose.name, live[i].pose.name);
        EXPECT_EQ(again[i].scan.points.size(), live[i].scan.points.size()) << live[i].pose.name;
        for (std::size_t k = 0; k < live[i].scan.points.size() && k < again[i].scan.points.size(); ++k) {
            d.point_m = std::max(d.point_m, static_cast<double>((again[i].scan.points[k] - live[i].scan.points[k]).norm()));
        }
        EXPECT_EQ(again[i].scan.colors.size(), live[i].scan.colors.size()) << live[i].pose.name;
        for (std::size_t k = 0; k < live[i].scan.colors.size() && k < again[i].scan.colors.size(); ++k) {
            for (int ch = 0; ch < 3; ++ch) d.color = std::max(d.color, std::abs(again[i].scan.colors[k][ch] - live[i].scan.colors[k][ch]));
        }
        // Registered again from the recorded odometry (without the mission's pose graph).
        const Eigen::Isometry3d e = live[i].pose.T_map_scan.inverse() * again[i].pose.T_map_scan;
        d.pose_m = std::max(d.pose_m, e.translation().norm());
        d.pose_deg = std::max(d.pose_deg, rad_to_deg(Eigen::AngleAxisd(e.linear()).angle()));
    }
    return d;
}

TEST(StationRosBag, ARecordedSessionReplaysFromItsBagToTheSameImages) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-bag"), session = dir / "session", bag = dir / "session.bag";
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const testing::CliRun run =
        testing::station("explore --ros --start 2,2,0 --max-scans 3 --out " + session.string() + " --record " + bag.string());
    ASSERT_EQ(run.exit_code, 3) << run.output << testing::read_file(dir / "sim-robot.log");  // the image limit
    EXPECT_NE(run.output.find("recording the session into"), std::string::npos) << run.output;
    ASSERT_TRUE(fs::exists(bag));

    const fs::path replayed = dir / "replayed";
    const testing::CliRun replay = testing::station("replay " + bag.string() + " --format rosbag --out " + replayed.string());
    ASSERT_EQ(replay.exit_code, 0) << replay.output;  // every image registered
    EXPECT_NE(replay.output.find("as nbv/images marked them"), std::string::npos) << replay.output;

    const std::vector<drivers::SessionImage> live = drivers::read_session_images(session);
    ASSERT_EQ(live.size(), 3u);
    const ReplayDifference d = difference(live, drivers::read_session_images(replayed));
    std::printf("replayed from the bag (%.1f MB): %zu images, points within %.3f mm, colours within %d of 255, poses within "
                "%.2f cm / %.3f deg\n",
                static_cast<double>(fs::file_size(bag)) / 1e6, live.size(), 1000 * d.point_m, d.color, 100 * d.pose_m, d.pose_deg);
    EXPECT_LT(d.point_m, 1e-3);
    EXPECT_EQ(d.color, 0);
    EXPECT_LT(d.pose_m, 0.01);
    EXPECT_LT(d.pose_deg, 0.2);

    // The unit's turn and the mounts from the bag's tf instead of its joint states: the same images.
    const fs::path from_tf = dir / "from-tf";
    const testing::CliRun tf = testing::station("replay " + bag.string() + " --format rosbag --rosi-angle tf --out " + from_tf.string());
    ASSERT_EQ(tf.exit_code, 0) << tf.output;
    EXPECT_NE(tf.output.find("the angles from tf"), std::string::npos) << tf.output;
    const ReplayDifference t = difference(live, drivers::read_session_images(from_tf));
    std::printf("replayed with the angles from tf: points within %.3f mm, colours within %d, poses within %.2f cm / %.3f deg\n",
                1000 * t.point_m, t.color, 100 * t.pose_m, t.pose_deg);
    EXPECT_LT(t.point_m, 1e-3);
    EXPECT_LE(t.color, 1);
    EXPECT_LT(t.pose_m, 0.01);
    EXPECT_LT(t.pose_deg, 0.2);

    // As any robot's bag, without the markers: a half turn of the unit at each stop.
    const fs::path split = dir / "split";
    const testing::CliRun halves =
        testing::station("replay " + bag.string() + " --format rosbag --images-topic none --out " + split.string());
    EXPECT_NE(halves.output.find("a half turn at each stop"), std::string::npos) << halves.output;
    const std::vector<drivers::SessionImage> stops = drivers::read_session_images(split);
    ASSERT_GE(stops.size(), live.size()) << halves.output;  // and more where the robot stood on at the end
    for (std::size_t i = 0; i < live.size(); ++i) {
        const Eigen::Isometry3d d = live[i].pose.T_map_scan.inverse() * stops[i].pose.T_map_scan;
        EXPECT_LT(d.translation().norm(), 0.02) << i;
        EXPECT_LT(rad_to_deg(Eigen::AngleAxisd(d.linear()).angle()), 0.5) << i;
    }
    std::printf("split by half turns: %zu images, the first %zu where the mission's were\n", stops.size(), live.size());

    // Not a bag: refused, naming the file.
    const fs::path garbage = dir / "garbage.bag";
    std::ofstream(garbage) << "#ROSBAG V2.0\nnot really";
    const testing::CliRun bad = testing::station("replay " + garbage.string() + " --format rosbag --out " + (dir / "bad").string());
    EXPECT_EQ(bad.exit_code, 2) << bad.output;
    EXPECT_NE(bad.output.find("garbage.bag: not a readable bag"), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(dir / "bad" / "poses.json"));
    // A bag without sweeps on the topic named, and two sources of images at once: refused by name.
    const testing::CliRun no_sweeps =
        testing::station("replay " + bag.string() + " --format rosbag --cloud-topic nothing --out " + (dir / "bad").string());
    EXPECT_EQ(no_sweeps.exit_code, 2) << no_sweeps.output;
    EXPECT_NE(no_sweeps.output.find("no sensor_msgs/PointCloud2 on /nothing"), std::string::npos) << no_sweeps.output;
    const testing::CliRun both = testing::station("replay " + bag.string() + " --format rosbag --cloud-topic cloud --rosi-angle tf --out " +
                                                  (dir / "bad").string());
    EXPECT_EQ(both.exit_code, 2) << both.output;
    EXPECT_NE(both.output.find("--cloud-topic or --rosi-angle tf, not both"), std::string::npos) << both.output;
    // Its camera taken as raw (its CameraInfo a plumb_bob of zeros): the pictures undistort, the replay goes on.
    const testing::CliRun raw = testing::station("replay " + bag.string() + " --format rosbag --camera-raw camera/image_rect_color --out " +
                                                 (dir / "raw").string());
    EXPECT_EQ(raw.exit_code, 0) << raw.output;
    EXPECT_FALSE(fs::exists(dir / "bad" / "poses.json"));
}

// A mission on an assembler's sweeps, recorded: its bag holds the sweeps and which one each image
// was, and the replay makes the same images of them.
TEST(StationRosBag, ASessionOnSweepsReplaysFromItsBag) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-bag-sweeps"), session = dir / "session", bag = dir / "session.bag";
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    const testing::CliRun run = testing::station("explore --ros --ros-cloud cloud --start 2,2,0 --max-scans 2 --out " + session.string() +
                                                 " --record " + bag.string());
    ASSERT_EQ(run.exit_code, 3) << run.output << testing::read_file(dir / "sim-robot.log");
    const fs::path replayed = dir / "replayed";
    const testing::CliRun replay =
        testing::station("replay " + bag.string() + " --format rosbag --cloud-topic cloud --out " + replayed.string());
    ASSERT_EQ(replay.exit_code, 0) << replay.output;
    const std::vector<drivers::SessionImage> live = drivers::read_session_images(session);
    ASSERT_EQ(live.size(), 2u);
    const ReplayDifference d = difference(live, drivers::read_session_images(replayed));
    std::printf("sweeps replayed from the bag (%.1f MB): points within %.3f mm, colours within %d, poses within %.2f cm / %.3f deg\n",
                static_cast<double>(fs::file_size(bag)) / 1e6, 1000 * d.point_m, d.color, 100 * d.pose_m, d.pose_deg);
    EXPECT_LT(d.point_m, 1e-3);
    EXPECT_EQ(d.color, 0);
    EXPECT_LT(d.pose_m, 0.01);
    EXPECT_LT(d.pose_deg, 0.2);
}

// A mission on a nodding unit's lines (the turn in tf), recorded: the replay from the bag's tf
// tells the tilting unit again and makes the same images of the marked lines; without the
// markers, a stroke at each stop.
TEST(StationRosBag, ANoddingUnitsSessionReplaysFromItsBag) {
    testing::ros_master();
    const fs::path dir = testing::temp_dir("ros-bag-nodding"), session = dir / "session", bag = dir / "session.bag";
    testing::StationProcess robot({"sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0",
                                   "--unit", "nodding"},
                                  dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());
    // One image: the replay registers a sequence pairwise, and two of these images 120 deg apart
    // share too little (+-50 deg of the 180 deg line's plane) for it, where the mission's map holds them.
    const testing::CliRun run = testing::station("explore --ros --ros-rosi-angle tf --start 2,2,0 --max-scans 1 --out " +
                                                 session.string() + " --record " + bag.string());
    ASSERT_EQ(run.exit_code, 3) << run.output << testing::read_file(dir / "sim-robot.log");
    const fs::path replayed = dir / "replayed";
    const testing::CliRun replay =
        testing::station("replay " + bag.string() + " --format rosbag --rosi-angle tf --out " + replayed.string());
    ASSERT_EQ(replay.exit_code, 0) << replay.output;
    EXPECT_NE(replay.output.find("the angles from tf (a tilting unit)"), std::string::npos) << replay.output;
    const std::vector<drivers::SessionImage> live = drivers::read_session_images(session);
    ASSERT_EQ(live.size(), 1u);
    const ReplayDifference d = difference(live, drivers::read_session_images(replayed));
    std::printf("a nodding unit's session replayed from the bag (%.1f MB): points within %.3f mm, colours within %d, poses within "
                "%.2f cm / %.3f deg\n",
                static_cast<double>(fs::file_size(bag)) / 1e6, 1000 * d.point_m, d.color, 100 * d.pose_m, d.pose_deg);
    EXPECT_LT(d.point_m, 1e-3);
    EXPECT_LE(d.color, 1);
    EXPECT_LT(d.pose_m, 0.01);
    EXPECT_LT(d.pose_deg, 0.2);

    const fs::path split = dir / "split";
    const testing::CliRun strokes = testing::station("replay " + bag.string() + " --format rosbag --rosi-angle tf --images-topic none --out " +
                                                     split.string());
    EXPECT_NE(strokes.output.find("a stroke at each stop"), std::string::npos) << strokes.output;
    const std::vector<drivers::SessionImage> stops = drivers::read_session_images(split);
    std::printf("split by strokes: %zu images\n", stops.size());
    EXPECT_GE(stops.size(), 1u);
    for (const drivers::SessionImage& image : live) {  // each of the mission's images has one of its stop's
        double nearest_m = 1e9;
        for (const drivers::SessionImage& s : stops) {
            nearest_m = std::min(nearest_m, (image.pose.T_map_scan.translation() - s.pose.T_map_scan.translation()).norm());
        }
        EXPECT_LT(nearest_m, 0.02) << image.pose.name;
    }
}

}  // namespace
}  // namespace nbv
