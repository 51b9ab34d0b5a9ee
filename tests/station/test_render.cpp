// The station's renderer: scenes as data (no GL), the session scene of a small fixed session
// (tests/data/sessions/room_a: the first three images of the built-in exploration), snapshot
// tests of its top, iso and grid views against golden PNGs, and `station render`'s errors.
//
// Snapshots: a view matches its golden when at most 0.5% of the pixels differ by more than 8
// levels in some channel. On a mismatch the actual picture and a diff picture are written to
// NBV_TEST_OUTPUT_DIR (the test's message names them). To regenerate the goldens on purpose:
//     NBV_UPDATE_GOLDENS=1 ctest --test-dir build -R Snapshot
// The goldens are tied to Mesa's llvmpipe (the tests force LIBGL_ALWAYS_SOFTWARE=1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "render/gl_renderer.hpp"
#include "render/session_ratings.hpp"
#include "render/session_scene.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv::station {
namespace {

const std::filesystem::path kSession = NBV_TEST_SESSION_DIR;

const SessionContents& room_a() {
    static const SessionContents s = load_session_contents(kSession);
    return s;
}

TEST(RenderScene, CameraMatricesPutTheTargetAheadAndTheEyeAtTheOrigin) {
    Camera c;
    c.eye = {1, 2, 3}, c.target = {4, 2, 3}, c.up = {0, 0, 1};
    const Eigen::Matrix4f V = c.view();
    EXPECT_TRUE((V * Eigen::Vector4f(1, 2, 3, 1)).head<3>().isZero(1e-6f));
    const Eigen::Vector4f ahead = V * Eigen::Vector4f(4, 2, 3, 1);
    EXPECT_NEAR(ahead.z(), -3.0f, 1e-5f);  // OpenGL looks down -z
    EXPECT_NEAR((V * Eigen::Vector4f(1, 2, 4, 1)).y(), 1.0f, 1e-5f);  // up is up
    // The projection puts the target in the middle of the picture, in front of the far plane.
    const Eigen::Vector4f clip = c.projection(16.0 / 9.0) * ahead;
    EXPECT_NEAR(clip.x() / clip.w(), 0.0f, 1e-5f);
    EXPECT_GT(clip.z() / clip.w(), -1.0f);
    EXPECT_LT(clip.z() / clip.w(), 1.0f);
}

TEST(RenderScene, VertexClusteringMergesRepeatedSurfacesAndKeepsTheirShape) {
    // Two copies of a 1 m square of 1 cm triangles, 2 mm apart (one wall in two images).
    ColoredMesh m;
    for (int copy = 0; copy < 2; ++copy) {
        const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
        for (int j = 0; j <= 100; ++j) {
            for (int i = 0; i <= 100; ++i) {
                m.positions.emplace_back(0.01f * i, 0.01f * j, 0.002f * copy);
                m.colors.emplace_back(0.2f + 0.6f * copy, 0.5f, 0.5f);
            }
        }
        for (int j = 0; j < 100; ++j) {
            for (int i = 0; i < 100; ++i) {
                const std::uint32_t a = base + j * 101 + i;
                m.indices.insert(m.indices.end(), {a, a + 1, a + 102, a, a + 102, a + 101});
            }
        }
    }
    const ColoredMesh c = cluster_vertices(m, 0.05);
    // About (1 / 0.05)^2 cells of 2 triangles, once, not twice.
    EXPECT_GT(c.triangles(), 400u);
    EXPECT_LT(c.triangles(), 1000u);
    Eigen::AlignedBox3f before, after;
    for (const auto& p : m.positions) before.extend(p);
    for (const auto& p : c.positions) after.extend(p);
    EXPECT_LT((before.min() - after.min()).norm(), 0.05f);
    EXPECT_LT((before.max() - after.max()).norm(), 0.05f);
    EXPECT_NEAR(c.colors[0].x(), 0.5f, 1e-4f);  // the two copies' colors averaged
    std::vector<bool> used(c.positions.size(), false);
    for (std::uint32_t i : c.indices) used[i] = true;
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);  // no vertex without a triangle
    EXPECT_EQ(cluster_vertices(m, 0.0).triangles(), m.triangles());
}

TEST(RenderScene, OrbitZoomAndPanMoveTheCameraAsAnOperatorExpects) {
    Camera c;
    c.eye = {10, 0, 0}, c.target = {0, 0, 0}, c.up = {0, 0, 1};
    c.orbit(M_PI / 2, 0.0);
    EXPECT_TRUE(c.eye.isApprox(Eigen::Vector3d(0, 10, 0), 1e-9));
    c.orbit(0.0, 3.0);  // clamped short of the pole
    EXPECT_LT(c.eye.z(), 10.0);
    EXPECT_NEAR((c.eye - c.target).norm(), 10.0, 1e-9);
    c.zoom(0.5);
    EXPECT_NEAR((c.eye - c.target).norm(), 5.0, 1e-9);
    const Eigen::Vector3d before = c.eye - c.target;
    c.pan(1.0, 0.0);
    EXPECT_TRUE((c.eye - c.target).isApprox(before, 1e-9));  // the view's direction stays
    EXPECT_NEAR(c.target.norm(), 1.0, 1e-9);
}

TEST(RenderScene, TheSessionSceneHoldsEveryImagesTrianglesInTheMapFrame) {
    const SessionContents& s = room_a();
    ASSERT_EQ(s.images.size(), 3u);
    std::size_t triangles = 0, points = 0;
    for (const auto& image : s.images) triangles += image.scan.triangles.size(), points += image.scan.points.size();
    EXPECT_GT(triangles, 100000u);
    const Scene scene = session_scene(s);
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.triangles(), triangles);
    EXPECT_EQ(scene.meshes[0].positions.size(), points);
    // Room A of the built-in building: x 0..6, y 2.1..7.1 (the world's), floor to ceiling.
    const Eigen::AlignedBox3f b = scene.bounds();
    EXPECT_GT(b.min().x(), -0.3f);
    EXPECT_LT(b.max().x(), 6.3f);
    EXPECT_GT(b.min().z(), -0.1f);
    EXPECT_LT(b.max().z(), 2.8f);
    // The robot stood at the start (4.6, 4.0) for all three images.
    const auto poses = robot_poses(s);
    ASSERT_EQ(poses.size(), 3u);
    for (const auto& p : poses) EXPECT_LT((p.head<2>() - Eigen::Vector2d(4.6, 4.0)).norm(), 0.05);
    EXPECT_FALSE(s.grid.empty());
    EXPECT_NEAR(s.grid.metres_per_pixel, 0.025, 1e-9);  // two pixels per 5 cm cell
    // With the overlay, one more mesh: two triangles for each known pixel of the grid.
    SessionSceneOptions overlay;
    overlay.grid_overlay = true;
    const Scene with_grid = session_scene(s, overlay);
    ASSERT_EQ(with_grid.meshes.size(), 2u);
    EXPECT_GT(with_grid.meshes[1].triangles(), 10000u);
}

TEST(RenderScene, AnUnregisteredImageIsLeftOutOfTheModelAndItsArrowIsRed) {
    const auto red_ends = [](const Scene& scene) {
        std::size_t red = 0;
        for (const LineSet& lines : scene.lines) {
            for (const Eigen::Vector3f& c : lines.colors) red += (c - Eigen::Vector3f(0.95f, 0.2f, 0.2f)).norm() < 1e-6f;
        }
        return red;
    };
    SessionContents s = room_a();
    const std::size_t red_before = red_ends(session_scene(s));
    s.images[1].pose.registered = false;
    const Scene scene = session_scene(s);
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.meshes[0].positions.size(), s.images[0].scan.points.size() + s.images[2].scan.points.size());
    EXPECT_EQ(scene.triangles(), s.images[0].scan.triangles.size() + s.images[2].scan.triangles.size());
    EXPECT_EQ(red_ends(scene), red_before + 6);  // the second image's arrow: three lines of two ends
}

// Compares with tests/golden/NAME.png (or writes it, with NBV_UPDATE_GOLDENS=1).
void expect_matches_golden(const cv::Mat& actual, const std::string& name) {
    const std::filesystem::path golden = std::filesystem::path(NBV_GOLDEN_DIR) / (name + ".png");
    const std::filesystem::path out_dir = NBV_TEST_OUTPUT_DIR;
    const char* update = std::getenv("NBV_UPDATE_GOLDENS");
    if (update && std::string(update) == "1") {
        ASSERT_TRUE(cv::imwrite(golden.string(), actual));
        std::printf("wrote golden %s\n", golden.c_str());
        return;
    }
    const cv::Mat expected = cv::imread(golden.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(expected.empty()) << golden << " is missing (NBV_UPDATE_GOLDENS=1 makes it)";
    ASSERT_EQ(expected.size(), actual.size());
    cv::Mat diff;
    cv::absdiff(expected, actual, diff);
    std::vector<cv::Mat> channels;
    cv::split(diff, channels);
    cv::Mat worst = cv::max(cv::max(channels[0], channels[1]), channels[2]);
    const int differing = cv::countNonZero(worst > 8);
    const double share = static_cast<double>(differing) / worst.total();
    std::printf("%s: %.4f%% of pixels differ by more than 8 levels\n", name.c_str(), 100.0 * share);
    if (share > 0.005) {
        std::filesystem::create_directories(out_dir);
        const auto actual_path = out_dir / (name + ".actual.png"), diff_path = out_dir / (name + ".diff.png");
        cv::imwrite(actual_path.string(), actual);
        cv::Mat amplified;
        cv::threshold(worst, amplified, 8, 255, cv::THRESH_BINARY);
        cv::imwrite(diff_path.string(), amplified);
        ADD_FAILURE() << name << ": " << 100.0 * share << "% of pixels differ by more than 8 levels (at most 0.5%); "
                      << "actual: " << actual_path << ", diff: " << diff_path;
    }
}

class Snapshot : public ::testing::Test {
protected:
    static void SetUpTestSuite() { ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1); }
};

TEST_F(Snapshot, TopIsoAndScanViewsOfTheSmallSession) {
    // What `station render` draws: merged triangles, the walls cut for the views from outside.
    const Scene scene = session_scene(room_a(), default_view_options(true));
    OffscreenRenderer renderer(640, 400);
    std::printf("renderer: %s, %zu triangles\n", renderer.description().c_str(), scene.triangles());
    renderer.set_scene(scene);
    const cv::Mat top = renderer.render(top_camera(scene.bounds(), 640.0 / 400.0));
    // Looked at from above, the room fills the middle: most pixels there are not background (the
    // floor under the robot, which no image saw, is).
    const cv::Mat middle = top(cv::Rect(220, 120, 200, 160));
    cv::Mat background_mask;
    cv::inRange(middle, cv::Scalar(36, 31, 28), cv::Scalar(40, 35, 33), background_mask);
    EXPECT_LT(cv::countNonZero(background_mask), middle.total() / 4);
    expect_matches_golden(top, "room_a_top");
    expect_matches_golden(renderer.render(iso_camera(scene.bounds())), "room_a_iso");
    renderer.set_scene(session_scene(room_a(), default_view_options(false)));
    expect_matches_golden(renderer.render(scan_camera(room_a().images[0].pose.T_map_scan)), "room_a_scan0");
}

TEST_F(Snapshot, GridViewWithItsLegend) {
    expect_matches_golden(grid_view(room_a(), {640, 400}), "room_a_grid");
}

TEST(RenderRatings, TheSessionsGridRatesItsViewsAndProposesTheNextOne) {
    const SessionRatings r = rate_session(room_a());
    EXPECT_GT(r.ratings.candidates, 1000u);
    ASSERT_TRUE(r.next_view.has_value()) << r.why_none;
    // Room A (x 0..6, y 2.1..7.1) still has views worth taking after the first ring: the next
    // one lies inside it, is reached from where the robot stands, and is rated.
    const Proposal& p = *r.next_view;
    EXPECT_GT(p.goal.x_m, 0.5);
    EXPECT_LT(p.goal.x_m, 5.5);
    EXPECT_GT(p.goal.y_m, 2.6);
    EXPECT_LT(p.goal.y_m, 6.6);
    ASSERT_GE(p.waypoints.size(), 2u);
    EXPECT_LT((p.waypoints.front() - Eigen::Vector2d(4.6, 4.0)).norm(), 0.05);
    EXPECT_GT(p.view.rating, 0.0);
    EXPECT_GT(p.view.gain, 0.1 * p.view.window_beams * 1.0);  // worth taking by the planner's rule
    // The overlay: one quad per candidate, and the arrows with the next view's.
    Scene scene;
    add_rating_overlay(scene, r, 0.0);
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_EQ(scene.meshes[0].triangles(), 2 * r.ratings.candidates);
    ASSERT_EQ(scene.lines.size(), 1u);
    EXPECT_GT(scene.lines[0].positions.size(), 100u);
    EXPECT_TRUE(heat_color(0.0).isApprox(Eigen::Vector3f(0.10f, 0.15f, 0.55f)));
    EXPECT_TRUE(heat_color(1.0).isApprox(Eigen::Vector3f(0.90f, 0.15f, 0.10f)));
}

TEST(RenderRatings, TheGridIsTheSessionRobotsAsInItsRobotFile) {
    // The same images with a robot file of a narrower robot: the grid, its candidate views and
    // the robot's poses are that robot's, as the mission's were; a corrupt file is named.
    const auto dir = testing::temp_dir("ratings_robot");
    const std::filesystem::path copy = dir / "room_a";
    std::filesystem::copy(kSession, copy, std::filesystem::copy_options::recursive);
    RobotDescription narrow;
    narrow.footprint_radius_m = 0.25;
    narrow.T_robot_scanner.translation().x() += 0.1;
    drivers::write_file_atomically(copy / "robot.yaml", drivers::robot_file_text(narrow));
    const SessionContents s = load_session_contents(copy);
    EXPECT_DOUBLE_EQ(s.robot.footprint_radius_m, 0.25);
    EXPECT_DOUBLE_EQ(room_a().robot.footprint_radius_m, RobotDescription{}.footprint_radius_m);  // no file: the default
    const SessionRatings r = rate_session(s), wide = rate_session(room_a());
    EXPECT_DOUBLE_EQ(r.grid.config().robot_radius_m, 0.25);
    EXPECT_GT(r.ratings.candidates, wide.ratings.candidates);  // closer to the walls
    // The scanner sits 0.1 m further forward on this robot: its floor position lies 0.1 m
    // from the default robot's, whatever the heading.
    const auto poses = robot_poses(s), default_poses = robot_poses(room_a());
    ASSERT_EQ(poses.size(), default_poses.size());
    EXPECT_NEAR((poses[0].head<2>() - default_poses[0].head<2>()).norm(), 0.1, 1e-6);
    drivers::write_file_atomically(copy / "robot.yaml", "footprint_radius_m: [1, 2\n");
    try {
        load_session_contents(copy);
        ADD_FAILURE() << "a corrupt robot.yaml was read";
    } catch (const drivers::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("robot.yaml"), std::string::npos) << e.what();
    }
}

TEST_F(Snapshot, RatingHeatMapFromAbove) {
    Scene scene = session_scene(room_a(), default_view_options(true));
    add_rating_overlay(scene, rate_session(room_a()), 0.0);
    OffscreenRenderer renderer(640, 400);
    renderer.set_scene(scene);
    expect_matches_golden(renderer.render(top_camera(scene.bounds(), 640.0 / 400.0)), "room_a_ratings");
}

TEST_F(Snapshot, GridViewWithTheRatingsAndTheNextView) {
    const SessionRatings r = rate_session(room_a());
    expect_matches_golden(grid_view(room_a(), {640, 400}, &r), "room_a_grid_ratings");
}

TEST(RenderCli, WritesAPictureAndRefusesBadInput) {
    const auto dir = testing::temp_dir("render_cli");
    const std::string session = kSession.string();
    const auto ok = testing::station("render " + session + " --view grid --size 320x200 --out " + (dir / "g.png").string());
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
    const cv::Mat g = cv::imread((dir / "g.png").string());
    EXPECT_EQ(g.cols, 320);
    EXPECT_EQ(g.rows, 200);
    const auto top = testing::station("render " + session + " --view top --size 320x200 --out " + (dir / "t.png").string());
    EXPECT_EQ(top.exit_code, 0) << top.output;
    EXPECT_NE(top.output.find("triangles"), std::string::npos) << top.output;
    // Orbiting, zooming and panning the view change the picture; a zero orbit does not.
    const auto iso = [&](const std::string& moves, const std::string& name) {
        const auto r = testing::station("render " + session + " --view iso --size 320x200 " + moves + " --out " + (dir / name).string());
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return cv::imread((dir / name).string());
    };
    const cv::Mat plain = iso("", "i0.png"), still = iso("--orbit 0,0 --zoom 1 --pan 0,0", "i1.png");
    const cv::Mat moved = iso("--orbit 90,10 --zoom 0.7 --pan 0.5,0", "i2.png");
    EXPECT_EQ(cv::norm(plain, still, cv::NORM_L1), 0.0);
    EXPECT_GT(cv::norm(plain, moved, cv::NORM_L1), 0.05 * 255 * plain.total());
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"render " + session + " --view side --out " + (dir / "x.png").string(), "expected top, iso, grid or scan:N"},
        {"render " + session + " --view scan:9 --out " + (dir / "x.png").string(), "the session has 3 images"},
        {"render " + session + " --view scan:x --out " + (dir / "x.png").string(), "scan:N needs an image number"},
        {"render " + session + " --size 10x10 --out " + (dir / "x.png").string(), "--size '10x10'"},
        {"render " + session + " --out " + (dir / "x.jpg").string(), "writes a .png file"},
        {"render " + session + " --out /nonexistent/dir/x.png", "/nonexistent/dir"},
        {"render " + session + " --camera 1,2,3 --out " + (dir / "x.png").string(), "--camera"},
        {"render " + session + " --camera 0,0,1,0,0,0,0,0,1 --out " + (dir / "x.png").string(), "UP must not point along the view"},
        {"render " + (dir / "nothing").string() + " --out " + (dir / "x.png").string(), "nothing"},
        {"render " + session + " --orbit 30 --out " + (dir / "x.png").string(), "--orbit"},
        {"render " + session + " --zoom 0 --out " + (dir / "x.png").string(), "--zoom"},
    };
    for (const Case& c : cases) {
        const auto run = testing::station(c.args);
        EXPECT_EQ(run.exit_code, 2) << c.args << "\n" << run.output;
        EXPECT_NE(run.output.find(c.message), std::string::npos) << c.args << "\n" << run.output;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
    // Without EGL (GLVND told of no vendor library): the message says what is missing and how
    // to get it, exit 2, nothing written.
    const auto no_egl = testing::station("render " + session + " --view top --out " + (dir / "x.png").string(),
                                         true, "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json");
    EXPECT_EQ(no_egl.exit_code, 2) << no_egl.output;
    EXPECT_NE(no_egl.output.find("apt-get install libegl-mesa0 libgl1-mesa-dri"), std::string::npos) << no_egl.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace nbv::station
