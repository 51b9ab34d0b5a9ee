// The simulator's truth as evaluation tools read it: truth.json, each image's pose error, and
// the stops (where the robot stood still) that the suite and `station gains` count.
#include <gtest/gtest.h>

#include <vector>

#include "nbv/drivers/sim/pose_errors.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

TEST(PoseErrors, StopsGroupTheImagesTakenWhereTheRobotStoodStill) {
    // A ring of three at the start, one image 1 m on, then two 3 cm apart (a turn in place
    // with a little slip), then one back at the start: a stop again, since it is not
    // consecutive with the first.
    const std::vector<TruthPose> truth = {{"scan000", {0, 0, 0}},      {"scan001", {0, 0, 2.1}},
                                          {"scan002", {0.01, 0, 4.2}}, {"scan003", {1, 0, 0}},
                                          {"scan004", {2, 0, 0}},      {"scan005", {2.03, 0, 3.1}},
                                          {"scan006", {0, 0, 0}}};
    const std::vector<Stop> stops = stops_of(truth);
    ASSERT_EQ(stops.size(), 4u);
    EXPECT_EQ(stops[0].first, 0u);
    EXPECT_EQ(stops[0].last, 2u);
    EXPECT_EQ(stops[1].first, 3u);
    EXPECT_EQ(stops[1].last, 3u);
    EXPECT_EQ(stops[2].first, 4u);
    EXPECT_EQ(stops[2].last, 5u);
    EXPECT_EQ(stops[3].first, 6u);
    EXPECT_EQ(stops[3].last, 6u);
    EXPECT_EQ(stops_of(truth, 0.005).size(), 6u);  // a tighter bound splits the slips
    EXPECT_TRUE(stops_of({}).empty());
}

TEST(PoseErrors, ATruthFileIsReadAndAMalformedOneNamed) {
    const auto dir = testing::temp_dir("pose_errors_truth");
    write_file_atomically(dir / "truth.json",
                          R"({"format": "nbv-simulator-truth", "version": 1, "images": [)"
                          R"({"name": "scan000", "x": 4.6, "y": 4.0, "yaw_deg": 90.0}]})");
    const std::vector<TruthPose> truth = read_truth_json(dir / "truth.json");
    ASSERT_EQ(truth.size(), 1u);
    EXPECT_EQ(truth[0].name, "scan000");
    EXPECT_NEAR(truth[0].pose.yaw_rad, M_PI / 2, 1e-12);
    write_file_atomically(dir / "bad.json", R"({"format": "nbv-simulator-truth", "images": [{"name": "a"}]})");
    try {
        read_truth_json(dir / "bad.json");
        ADD_FAILURE() << "a truth without poses was read";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace nbv::drivers
