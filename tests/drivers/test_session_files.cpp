// poses.json: written, read back, and refused with a clear message when malformed.
#include <gtest/gtest.h>

#include <fstream>

#include "nbv/drivers/io/journal_files.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

TEST(SessionFiles, PosesRoundTripRowMajor) {
    const auto dir = testing::temp_dir("session_poses");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(1.5, -2, 0.85);
    write_poses_json(dir / "poses.json", {{"scan000", Eigen::Isometry3d::Identity(), true, ""},
                                          {"scan001", T, false, "too little overlap"}});
    const auto poses = read_poses_json(dir / "poses.json");
    ASSERT_EQ(poses.size(), 2u);
    EXPECT_EQ(poses[1].name, "scan001");
    EXPECT_TRUE(poses[1].T_map_scan.isApprox(T, 1e-12));
    EXPECT_FALSE(poses[1].registered);
    EXPECT_EQ(poses[1].failure, "too little overlap");
    // Row-major: the translation is entries 3, 7 and 11.
    const std::string text = testing::read_file(dir / "poses.json");
    EXPECT_NE(text.find("\"T_map_scan\""), std::string::npos);
    EXPECT_NE(text.find("1.5,\n"), std::string::npos);
}

TEST(SessionFiles, TheModelHoldsTheRegisteredImagesOnly) {
    // An image whose registration failed lies at its odometry guess: kept in the session, out
    // of the model (export and evaluate), as it is out of the planner's grid.
    const auto image = [](const std::string& name, double x, bool registered) {
        SessionImage i;
        i.pose.name = name;
        i.pose.T_map_scan.translation() = Eigen::Vector3d(x, 0, 0);
        i.pose.registered = registered;
        i.scan.points = {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)};
        i.scan.remission = {0.2f, 0.4f};
        return i;
    };
    const ScanMesh model =
        session_model_points({image("scan000", 0, true), image("scan001", 5, false), image("scan002", 2, true)});
    ASSERT_EQ(model.vertices.size(), 4u);
    EXPECT_TRUE(model.vertices[0].isApprox(Eigen::Vector3f(1, 0, 0)));
    EXPECT_TRUE(model.vertices[2].isApprox(Eigen::Vector3f(3, 0, 0)));  // scan002's, moved by 2 m
    EXPECT_EQ(model.remission.size(), 4u);
    EXPECT_EQ(model.normals.size(), 4u);
}

TEST(SessionFiles, MalformedPosesAreRefusedWithTheReason) {
    const auto dir = testing::temp_dir("session_bad");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"{\n  \"scans\": [\n  {\"name\": \"a\",,}\n]}", "poses.json:3: not valid JSON"},
        {"[]", "a \"scans\" array"},
        {"{\"scans\": [{\"T_map_scan\": []}]}", "scans[0]: no \"name\""},
        {"{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [1, 2]}]}", "16 numbers"},
        {"{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]}]}",
         "last row"},
        {"{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]}",
         "not a rotation"},
        {"{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [1,0,0,\"x\", 0,1,0,0, 0,0,1,0, 0,0,0,1]}]}",
         "entry 3 is not a finite number"},
        // Found by the fuzzer (tests/fuzz): nlohmann's out_of_range and type_error escaped as
        // other exceptions than FileError.
        {"{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [1e837]}]}", "poses.json: not valid JSON: [json.exception.out_of_range.406]"},
        {"{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], \"registered\": 5}]}",
         "scans[0]: \"registered\" must be true or false"},
        {"{\"scans\": [{\"name\": \"a\", \"T_map_scan\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], \"failure\": []}]}",
         "scans[0]: \"failure\" must be a string"},
    };
    for (const auto& [content, expected] : cases) {
        SCOPED_TRACE(content);
        std::ofstream(dir / "poses.json") << content;
        try {
            read_poses_json(dir / "poses.json");
            ADD_FAILURE() << "accepted";
        } catch (const FileError& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
    }
}

// The journal keeps every record appended, across writers, and leaves out a torn last line (a
// process killed within its write).
TEST(Journal, KeepsWholeRecordsAndLeavesOutATornLastLine) {
    const auto dir = testing::temp_dir("journal_lines");
    const auto path = dir / "journal.jsonl";
    {
        JournalWriter journal(path);
        journal.append("{\"a\": 1}");
        journal.append("{\"b\": 2}");
        EXPECT_THROW(journal.append("two\nlines"), FileError);
    }
    JournalWriter(path).append("{\"c\": 3}");  // a later run appends
    JournalLines read = read_journal(path);
    EXPECT_EQ(read.records, (std::vector<std::string>{"{\"a\": 1}", "{\"b\": 2}", "{\"c\": 3}"}));
    EXPECT_FALSE(read.torn_tail);
    std::ofstream(path, std::ios::app) << "{\"d\": ";  // killed while writing
    read = read_journal(path);
    EXPECT_EQ(read.records.size(), 3u);
    EXPECT_TRUE(read.torn_tail);
    EXPECT_THROW(read_journal(dir / "missing.jsonl"), FileError);
    EXPECT_THROW(read_journal(dir), FileError);  // a folder
}

}  // namespace
}  // namespace nbv::drivers
