// Textures at the camera's resolution: a one-image session of the built-in building facing its
// poster (made by `station explore`, as a user makes one), its model textured from the image's
// camera picture, rendered from the camera's own pose and from 0.4 m nearer. From its camera the
// textured model must be the picture, and from nearer look as the world does to the simulated
// camera there: its colours near the camera's and its detail (gradient energy) near the camera's,
// where one colour per depth-image point blurs it. (The vertex colours are drawn lit by the
// headlight and the pictures unlit, so their colour error holds the light too; the detail
// compares like with like.)
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/drivers/world/world_loader.hpp"
#include "nbv/engine/math/angles.hpp"
#include "render/gl_renderer.hpp"
#include "render/mesh_export.hpp"
#include "render/session_model.hpp"
#include "render/session_scene.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv::station {
namespace {

// Where the session is made, once a run (a fresh folder of the test's own).
const std::filesystem::path& poster_session_dir() {
    static const std::filesystem::path dir = testing::temp_dir("poster") / "session";
    return dir;
}

// Made once, by the command a user runs: the robot in the built-in building's first room, its
// camera on the poster, one image.
const SessionContents& session() {
    static const SessionContents s = [] {
        const auto run = testing::station("explore --start 1.6,4.1,180 --max-scans 1 --force --out " + poster_session_dir().string());
        if (run.exit_code != 3) throw std::runtime_error("explore (exit 3 expected: the image limit): " + run.output);
        return load_session_contents(poster_session_dir());
    }();
    return s;
}

class Textures : public ::testing::Test {
protected:
    static void SetUpTestSuite() { ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1); }
};

// A flat wall `half_width_m` to each side of the camera's axis at `depth_m` before it, as image
// `name`'s points (its scanner frame, 2 cm apart, facing the camera) with a uniform picture.
struct WallImage {
    drivers::SessionImage image;
    std::shared_ptr<const RgbImage> picture;
};
WallImage wall_image(const std::string& name, const RobotDescription& robot, double depth_m, double half_width_m,
                     const Eigen::Isometry3d& T_map_camera, Rgb8 colour) {
    WallImage w;
    w.image.pose.name = w.image.scan.name = name;
    w.image.pose.T_map_scan = T_map_camera * robot.T_scanner_camera.inverse();
    const int cols = static_cast<int>(2 * half_width_m / 0.02) + 1, rows = 61;  // 1.2 m high
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const Eigen::Vector3d in_camera(-half_width_m + 0.02 * c, -0.6 + 0.02 * r, depth_m);
            w.image.scan.points.push_back((robot.T_scanner_camera * in_camera).cast<float>());
        }
    }
    for (int r = 0; r + 1 < rows; ++r) {
        for (int c = 0; c + 1 < cols; ++c) {
            const int a = r * cols + c, b = a + 1, d = a + cols;  // counter-clockwise seen from the camera
            w.image.scan.triangles.emplace_back(a, d, b);
            w.image.scan.triangles.emplace_back(b, d, d + 1);
        }
    }
    auto picture = std::make_shared<RgbImage>();
    picture->width = robot.camera.width_px, picture->height = robot.camera.height_px;
    for (int i = 0; i < picture->width * picture->height; ++i) picture->rgb.insert(picture->rgb.end(), colour.begin(), colour.end());
    w.picture = picture;
    return w;
}

TEST(TexturedModel, WhereTwoPicturesShowASurfaceTheOneWithMorePixelsPerMetreDrawsIt) {
    const RobotDescription robot;
    // The same wall, 4 m wide, seen from 2 m (its camera sees the middle 2.6 m) and from 4 m
    // behind it on the same axis (its camera sees all of it, at half the pixels per metre).
    const Eigen::Isometry3d near_camera = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d far_camera = near_camera;
    far_camera.translation().z() -= 2.0;
    const WallImage near = wall_image("near", robot, 2.0, 2.0, near_camera, {255, 0, 0});
    const WallImage far = wall_image("far", robot, 4.0, 2.0, far_camera, {0, 0, 255});
    const SessionModel model = session_model({near.image, far.image}, {near.picture, far.picture}, robot);
    ASSERT_EQ(model.textured.size(), 2u);
    const TexturedMesh& a = model.textured[0].name == "near" ? model.textured[0] : model.textured[1];
    const TexturedMesh& b = model.textured[0].name == "near" ? model.textured[1] : model.textured[0];
    ASSERT_EQ(a.name, "near");
    ASSERT_EQ(b.name, "far");
    // The near picture draws the middle, the far one the sides; each cube by one of them.
    float a_max_x = 0, b_min_abs_x = 10;
    for (const auto& p : a.positions) a_max_x = std::max(a_max_x, std::abs(p.x()));
    for (std::size_t t = 0; t < b.indices.size(); t += 3) {
        const Eigen::Vector3f c = (b.positions[b.indices[t]] + b.positions[b.indices[t + 1]] + b.positions[b.indices[t + 2]]) / 3.0f;
        b_min_abs_x = std::min(b_min_abs_x, std::abs(c.x()));
    }
    std::printf("near picture to |x| %.2f m, far from |x| %.2f m; %zu and %zu triangles, %zu untextured\n", a_max_x, b_min_abs_x,
                a.triangles(), b.triangles(), model.colored.triangles());
    EXPECT_NEAR(a_max_x, 2.0 * 320.0 / 500.0, 0.15);  // the near camera's half view at 2 m
    EXPECT_GT(b_min_abs_x, 2.0 * 320.0 / 500.0 - 0.25);
    const std::size_t per_image = near.image.scan.triangles.size();
    EXPECT_GT(a.triangles(), per_image / 2);
    EXPECT_LT(a.triangles() + b.triangles() + model.colored.triangles(), per_image * 11 / 10);  // not drawn twice
    // Without textures both images' triangles are drawn, by their vertex colours.
    SessionModelOptions plain;
    plain.textures = false;
    const SessionModel coloured = session_model({near.image, far.image}, {near.picture, far.picture}, robot, plain);
    EXPECT_TRUE(coloured.textured.empty());
    EXPECT_EQ(coloured.colored.triangles(), 2 * per_image);
}

// The view of the image's camera (moved by `moved`, in the map frame): its pose, axes (OpenCV's:
// x right, y down, z forward) and field of view.
Camera picture_camera(const SessionContents& s, const Eigen::Vector3d& moved = Eigen::Vector3d::Zero()) {
    Eigen::Isometry3d T = s.images.at(0).pose.T_map_scan * s.robot.T_scanner_camera;
    T.translation() += moved;
    Camera c;
    c.eye = T.translation();
    c.target = c.eye + T.linear().col(2);
    c.up = -T.linear().col(1);
    c.fov_y_rad = 2.0 * std::atan(0.5 * s.robot.camera.height_px / s.robot.camera.fy_px);
    return c;
}

cv::Mat bgr_of(const RgbImage& p) {
    cv::Mat rgb(p.height, p.width, CV_8UC3, const_cast<std::uint8_t*>(p.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

cv::Mat picture_bgr(const SessionContents& s) { return bgr_of(*s.pictures.at(0)); }

cv::Mat render_model(const SessionContents& s, bool textures, bool only_textured = false,
                     const Eigen::Vector3d& moved = Eigen::Vector3d::Zero()) {
    SessionSceneOptions options;
    options.textures = textures;
    Scene scene = session_scene(s, options);
    scene.lines.clear();  // the robot's arrow and path
    if (only_textured) scene.meshes.clear(), scene.background = {1.0f, 0.0f, 1.0f};
    OffscreenRenderer renderer(s.robot.camera.width_px, s.robot.camera.height_px);
    renderer.set_scene(scene);
    return renderer.render(picture_camera(s, moved));
}

// Where the textured triangles cover the view (the background is magenta there), off the
// silhouettes' edges.
cv::Mat textured_mask(const SessionContents& s, const Eigen::Vector3d& moved = Eigen::Vector3d::Zero()) {
    cv::Mat mask;
    cv::inRange(render_model(s, true, true, moved), cv::Scalar(255, 0, 255), cv::Scalar(255, 0, 255), mask);
    cv::bitwise_not(mask, mask);
    cv::erode(mask, mask, cv::Mat(), {-1, -1}, 2);
    return mask;
}

// The three channels' mean absolute difference, summed, over `mask`.
double colour_error(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    const cv::Scalar m = cv::mean(diff, mask);
    return m[0] + m[1] + m[2];
}

// Mean squared gradient (Sobel on grey levels) over `mask`.
double gradient_energy(const cv::Mat& bgr, const cv::Mat& mask) {
    cv::Mat grey, gx, gy;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::Sobel(grey, gx, CV_32F, 1, 0);
    cv::Sobel(grey, gy, CV_32F, 0, 1);
    const cv::Mat energy = gx.mul(gx) + gy.mul(gy);
    return cv::mean(energy, mask)[0];
}

TEST_F(Textures, ThePictureDrawsTheTrianglesItShowsWholeAndVertexColoursTheRest) {
    ASSERT_EQ(session().pictures.size(), 1u);
    ASSERT_TRUE(session().pictures[0]);
    const Scene textured = session_scene(session());
    SessionSceneOptions plain;
    plain.textures = false;
    const Scene coloured = session_scene(session(), plain);
    ASSERT_EQ(textured.textured.size(), 1u);
    EXPECT_EQ(textured.textured[0].name, "scan000");
    EXPECT_EQ(textured.textured[0].texture, session().pictures[0]);
    EXPECT_TRUE(coloured.textured.empty());
    // Every triangle drawn once, by the picture or by its vertex colours (one image: nothing
    // overlaps).
    ASSERT_EQ(coloured.meshes.size(), 1u);
    EXPECT_GT(textured.textured[0].triangles(), 20000u);
    EXPECT_EQ(textured.triangles(), coloured.triangles());
    for (const Eigen::Vector2f& uv : textured.textured[0].uvs) {
        ASSERT_TRUE(uv.x() >= 0.0f && uv.x() <= 1.0f && uv.y() >= 0.0f && uv.y() <= 1.0f) << uv.transpose();
    }
}

TEST_F(Textures, SeenFromItsCameraTheTexturedModelIsThePictureAndAsSharp) {
    const cv::Mat picture = picture_bgr(session());
    const cv::Mat mask = textured_mask(session());
    const double covered = static_cast<double>(cv::countNonZero(mask)) / mask.total();
    std::printf("textured triangles cover %.1f%% of the camera's view\n", 100.0 * covered);
    EXPECT_GT(covered, 0.5);

    const cv::Mat with_texture = render_model(session(), true), with_colours = render_model(session(), false);
    const double error = colour_error(with_texture, picture, mask), vertex_error = colour_error(with_colours, picture, mask);
    const double sharp = gradient_energy(picture, mask), textured_sharp = gradient_energy(with_texture, mask),
                 coloured_sharp = gradient_energy(with_colours, mask);
    std::printf("against the picture: textured %.1f, vertex colours %.1f levels (sum of channels' mean); "
                "gradient energy picture %.0f, textured %.0f, vertex colours %.0f\n",
                error, vertex_error, sharp, textured_sharp, coloured_sharp);
    EXPECT_LT(error, 3.0);  // each pixel its own texel
    EXPECT_LT(error, 0.2 * vertex_error);
    EXPECT_GT(textured_sharp, 0.7 * sharp);
    EXPECT_GT(textured_sharp, 1.5 * coloured_sharp);
}

TEST_F(Textures, FromNearerTheTexturedModelLooksAsTheWorldDoes) {
    // 0.4 m nearer the poster (the robot faces -x): the textured model against what the simulated
    // camera sees from there, the world's texture.
    const Eigen::Vector3d moved(-0.4, 0.0, 0.0);
    const drivers::WorldMesh building = drivers::load_world(testing::builtin_world());
    drivers::SimulatedRobot there(building, {1.2, 4.1, deg_to_rad(180)}, session().robot);
    const cv::Mat truth = bgr_of(there.camera().capture()), mask = textured_mask(session(), moved);
    const double covered = static_cast<double>(cv::countNonZero(mask)) / mask.total();
    const cv::Mat with_texture = render_model(session(), true, false, moved), with_colours = render_model(session(), false, false, moved);
    const double error = colour_error(with_texture, truth, mask), vertex_error = colour_error(with_colours, truth, mask);
    const double sharp = gradient_energy(truth, mask), textured_sharp = gradient_energy(with_texture, mask),
                 coloured_sharp = gradient_energy(with_colours, mask);
    std::printf("0.4 m nearer, %.1f%% covered: against the simulated camera textured %.1f, vertex colours %.1f levels; "
                "gradient energy camera %.0f, textured %.0f, vertex colours %.0f\n",
                100.0 * covered, error, vertex_error, sharp, textured_sharp, coloured_sharp);
    EXPECT_GT(covered, 0.5);
    EXPECT_LT(error, 0.6 * vertex_error);
    EXPECT_GT(textured_sharp, 0.5 * sharp);
    EXPECT_GT(textured_sharp, 1.5 * coloured_sharp);
}

// A session whose camera picture is no JPEG: render and export exit 2 naming the file, and the
// session is left as it was.
TEST(TexturesCli, AnUnreadablePictureIsNamedWithExitCode2) {
    (void)session();  // made where this test runs alone
    const auto dir = testing::temp_dir("textures_bad_picture");
    const auto session = dir / "session";
    std::filesystem::copy(poster_session_dir(), session, std::filesystem::copy_options::recursive);
    const auto picture = session / "images" / "scan000.jpg";
    { std::ofstream(picture, std::ios::trunc) << "not a jpeg"; }
    for (const std::string& command : {"render " + session.string() + " --out " + (dir / "x.png").string(),
                                       "export " + session.string() + " --format glb --out " + (dir / "x.glb").string()}) {
        SCOPED_TRACE(command);
        const auto run = testing::station(command);
        EXPECT_EQ(run.exit_code, 2) << run.output;
        EXPECT_NE(run.output.find("scan000.jpg: not a readable JPEG"), std::string::npos) << run.output;
    }
    EXPECT_TRUE(std::filesystem::exists(session / "images" / "scan000.ply"));
}

// The picture's colour (RGB) at picture coordinates (0, 0) top-left.
cv::Vec3b picture_at(const cv::Mat& bgr, float u, float v) {
    const int x = std::clamp(static_cast<int>(u * bgr.cols), 0, bgr.cols - 1), y = std::clamp(static_cast<int>(v * bgr.rows), 0, bgr.rows - 1);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
    return {c[2], c[1], c[0]};
}

TEST_F(Textures, ExportsCarryThePicturesAndReimportWithThem) {
    SessionSceneOptions options;
    options.cluster_cell_m = 0.04;  // station export's default
    const Scene scene = session_scene(session(), options);
    ASSERT_EQ(scene.textured.size(), 1u);
    const TexturedMesh& textured = scene.textured[0];
    const cv::Mat picture = picture_bgr(session());
    const auto dir = testing::temp_dir("export_textured");
    for (const char* name : {"glb", "gltf", "obj"}) {
        SCOPED_TRACE(name);
        const auto path = dir / (std::string("model.") + name);
        const auto run = testing::station("export " + poster_session_dir().string() + " --format " + name + " --out " + path.string());
        ASSERT_EQ(run.exit_code, 0) << run.output;
        EXPECT_NE(run.output.find("textured from 1 pictures"), std::string::npos) << run.output;
        Assimp::Importer importer;
        const aiScene* s = importer.ReadFile(path.string(), 0);
        ASSERT_NE(s, nullptr) << importer.GetErrorString();
        // The textured mesh: its triangles, its picture coordinates and its material's picture.
        const aiMesh* m = nullptr;
        for (unsigned int k = 0; k < s->mNumMeshes; ++k) {
            if (s->mMeshes[k]->mTextureCoords[0] && s->mMeshes[k]->mNumFaces == textured.triangles()) m = s->mMeshes[k];
        }
        ASSERT_NE(m, nullptr) << "no mesh with picture coordinates and the textured triangles";
        aiString file;
        ASSERT_EQ(s->mMaterials[m->mMaterialIndex]->GetTexture(aiTextureType_DIFFUSE, 0, &file), aiReturn_SUCCESS);
        cv::Mat exported;
        if (const aiTexture* embedded = s->GetEmbeddedTexture(file.C_Str())) {  // glb, gltf: in the file
            ASSERT_EQ(embedded->mHeight, 0u);  // compressed
            const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8UC1, embedded->pcData);
            exported = cv::imdecode(bytes, cv::IMREAD_COLOR);
        } else {
            EXPECT_EQ(std::string(name), "obj");
            EXPECT_STREQ(file.C_Str(), "model_scan000.jpg");
            exported = cv::imread((dir / file.C_Str()).string(), cv::IMREAD_COLOR);
        }
        ASSERT_EQ(exported.cols, picture.cols);
        ASSERT_EQ(exported.rows, picture.rows);
        // Each 97th triangle's corners have the model's picture coordinates (assimp's v runs up),
        // and the exported picture is the image's there within JPEG's error.
        int checked = 0;
        for (unsigned int f = 0; f < m->mNumFaces; f += 97, ++checked) {
            for (int k = 0; k < 3; ++k) {
                const aiVector3D uv = m->mTextureCoords[0][m->mFaces[f].mIndices[k]];
                const Eigen::Vector2f& want_uv = textured.uvs[textured.indices[3 * f + k]];
                ASSERT_NEAR(uv.x, want_uv.x(), 1e-5) << "triangle " << f;
                ASSERT_NEAR(1.0f - uv.y, want_uv.y(), 1e-5) << "triangle " << f;
                const cv::Vec3b got = picture_at(exported, uv.x, 1.0f - uv.y), want = picture_at(picture, uv.x, 1.0f - uv.y);
                for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], want[c], 24) << "triangle " << f;
            }
        }
        EXPECT_GT(checked, 20);
    }
    const auto validated = testing::run_shell("node " + std::string(NBV_JS_TOOLS_DIR) + "/validate_gltf.js " + (dir / "model.glb").string() + " 2>&1");
    EXPECT_EQ(validated.exit_code, 0) << validated.output;
    EXPECT_NE(validated.output.find("\"errors\":0,\"warnings\":0"), std::string::npos) << validated.output;
}

}  // namespace
}  // namespace nbv::station
