// `station review`: a finished or partial session's contents and its views as pictures.
#include <gtest/gtest.h>

#include <fstream>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv::station {
namespace {

const std::filesystem::path kSession = NBV_TEST_SESSION_DIR;

TEST(Review, PrintsTheSessionAndWritesItsViews) {
    const auto dir = testing::temp_dir("review");
    const auto out = dir / "pictures";
    const auto run = testing::station("review " + kSession.string() + " --size 320x200 --out " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("3 images, 3 registered"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("the image limit (3) is reached"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("next view: ("), std::string::npos) << run.output;
    for (const char* name : {"top.png", "iso.png", "grid.png", "ratings.png"}) {
        const cv::Mat picture = cv::imread((out / name).string());
        EXPECT_EQ(picture.cols, 320) << name;
        EXPECT_EQ(picture.rows, 200) << name;
    }
    // The pictures are not replaced without --force; with it they are.
    const auto again = testing::station("review " + kSession.string() + " --size 320x200 --out " + out.string());
    EXPECT_EQ(again.exit_code, 2);
    EXPECT_NE(again.output.find("not empty"), std::string::npos) << again.output;
    EXPECT_EQ(testing::station("review " + kSession.string() + " --size 320x200 --force --out " + out.string()).exit_code, 0);
    // Any view, as asked; an unknown one is refused before anything is written.
    const auto chosen = testing::station("review " + kSession.string() + " --size 320x200 --views scan:2,grid --out " +
                                         (dir / "chosen").string());
    ASSERT_EQ(chosen.exit_code, 0) << chosen.output;
    EXPECT_TRUE(std::filesystem::exists(dir / "chosen" / "scan_2.png"));
    EXPECT_FALSE(std::filesystem::exists(dir / "chosen" / "iso.png"));
    const auto bad = testing::station("review " + kSession.string() + " --views top,side --out " + (dir / "bad").string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("--views: view 'side'"), std::string::npos) << bad.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
    const auto beyond = testing::station("review " + kSession.string() + " --views scan:7 --out " + (dir / "beyond").string());
    EXPECT_EQ(beyond.exit_code, 2);
    EXPECT_NE(beyond.output.find("the session has 3 images"), std::string::npos) << beyond.output;
}

TEST(Review, APartialSessionWithoutSummaryOrGridStillShowsItsImages) {
    const auto dir = testing::temp_dir("review_partial");
    const auto partial = dir / "session";
    std::filesystem::create_directories(partial / "images");
    std::filesystem::copy_file(kSession / "poses.json", partial / "poses.json");
    for (const auto& f : std::filesystem::directory_iterator(kSession / "images")) {
        std::filesystem::copy_file(f.path(), partial / "images" / f.path().filename());
    }
    const auto run = testing::station("review " + partial.string() + " --size 320x200 --out " + (dir / "p").string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("partial session"), std::string::npos) << run.output;
    EXPECT_TRUE(std::filesystem::exists(dir / "p" / "iso.png"));
    // A corrupt image names the file.
    std::filesystem::resize_file(partial / "images" / "scan001.ply", 1000);
    const auto corrupt = testing::station("review " + partial.string() + " --size 320x200 --out " + (dir / "q").string());
    EXPECT_EQ(corrupt.exit_code, 2);
    EXPECT_NE(corrupt.output.find("scan001.ply"), std::string::npos) << corrupt.output;
}

// A summary.json, grid.yaml or robot.yaml whose keys have the wrong type or shape: review (and
// render, for the robot file) names the file and the key with exit code 2 (before: an "end_reason" that is a number ended review with exit 1 and
// "error: [json.exception.type_error.302] ...", no file named). Missing keys are fine (older
// sessions).
TEST(Review, AMalformedSummaryGridOrRobotFileIsNamedWithExitCode2) {
    const auto dir = testing::temp_dir("review_malformed");
    const auto session = dir / "session";
    std::filesystem::copy(kSession, session, std::filesystem::copy_options::recursive);
    struct Case {
        const char* file;
        std::string text;
        const char* expected;
    };
    const std::vector<Case> cases = {
        {"summary.json", R"({"doors": [{}]})", "a door has no \"position\""},
        {"summary.json", R"({"doors": [{"position": [1]}]})", "a door's \"position\" must be a list of two numbers"},
        {"summary.json", R"({"end_reason": 5})", "\"end_reason\" has the wrong type (number)"},
        {"summary.json", R"({"log": {"event": "proposal"}})", "\"log\" must be a list"},
        {"summary.json", R"({"log": [{"event": "proposal", "waypoints": [[0, 0], ["a", 1]]}]})", "a waypoint must be a list of two numbers"},
        {"summary.json", R"({"refused_motions": 1e300})", "\"refused_motions\" is no count"},
        {"summary.json", "[1, 2]", "the summary must be an object"},
        {"summary.json", "{", "not JSON"},
        {"grid.yaml", "resolution: -1\norigin: [0, 0, 0]\n", "no usable resolution and origin"},
        {"grid.yaml", "resolution: nan\norigin: [0, 0, 0]\n", "no usable resolution and origin"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const std::string before = testing::read_file(session / c.file);
        std::ofstream(session / c.file, std::ios::trunc) << c.text;
        const auto run = testing::station("review " + session.string() + " --views top --size 160x100 --force --out " +
                                          (dir / "views").string());
        EXPECT_EQ(run.exit_code, 2) << run.output;
        EXPECT_NE(run.output.find(c.file), std::string::npos) << run.output;
        EXPECT_NE(run.output.find(c.expected), std::string::npos) << run.output;
        std::ofstream(session / c.file, std::ios::trunc) << before;
    }
    // The session's robot rebuilds its grid: a corrupt robot.yaml is named, not replaced by the
    // default robot.
    std::ofstream(session / "robot.yaml") << "footprint_radius_m: -1\n";
    const std::vector<std::string> commands = {
        "review " + session.string() + " --views grid --size 160x100 --force --out " + (dir / "views").string(),
        "render " + session.string() + " --view grid --size 160x100 --out " + (dir / "g.png").string()};
    for (const std::string& command : commands) {
        SCOPED_TRACE(command);
        const auto run = testing::station(command);
        EXPECT_EQ(run.exit_code, 2) << run.output;
        EXPECT_NE(run.output.find("robot.yaml"), std::string::npos) << run.output;
        EXPECT_NE(run.output.find("footprint_radius_m"), std::string::npos) << run.output;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "g.png"));
    std::filesystem::remove(session / "robot.yaml");
    std::ofstream(session / "summary.json", std::ios::trunc) << "{}";  // every key missing: fine
    const auto run = testing::station("review " + session.string() + " --views top --size 160x100 --force --out " +
                                      (dir / "views").string());
    EXPECT_EQ(run.exit_code, 0) << run.output;
}

}  // namespace
}  // namespace nbv::station
