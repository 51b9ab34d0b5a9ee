// `station export` through assimp: each mesh format re-imports with the same vertices (or one per
// triangle corner where the format has no shared vertices), in metres, with its axes; glb keeps
// the vertex colors. Bad formats and extensions exit 2.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>
#include <opencv2/imgcodecs.hpp>

#include "render/mesh_export.hpp"
#include "render/session_scene.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

extern char** environ;

namespace nbv::station {
namespace {

const std::filesystem::path kSession = NBV_TEST_SESSION_DIR;

TEST(Export, EveryMeshFormatReimportsWithItsVerticesAndAxes) {
    SessionSceneOptions options;
    options.cluster_cell_m = 0.04;  // station export's default
    const Scene scene = session_scene(load_session_contents(kSession), options);
    ASSERT_EQ(scene.meshes.size(), 1u);
    const ColoredMesh& model = scene.meshes[0];
    const auto dir = testing::temp_dir("export_formats");
    for (const char* name : {"glb", "gltf", "obj", "dae", "stl"}) {
        SCOPED_TRACE(name);
        const MeshFormat format = mesh_format_from_name(name);
        const auto path = dir / (std::string("model") + mesh_format_extension(format));
        const auto run = testing::station("export " + kSession.string() + " --format " + name + " --out " + path.string());
        ASSERT_EQ(run.exit_code, 0) << run.output;
        Assimp::Importer importer;
        const aiScene* s = importer.ReadFile(path.string(), 0);
        ASSERT_NE(s, nullptr) << importer.GetErrorString();
        std::size_t vertices = 0, faces = 0;
        Eigen::AlignedBox3f box;
        bool colors = false;
        for (unsigned int k = 0; k < s->mNumMeshes; ++k) {
            const aiMesh* m = s->mMeshes[k];
            vertices += m->mNumVertices, faces += m->mNumFaces;
            colors |= m->mColors[0] != nullptr;
            for (unsigned int i = 0; i < m->mNumVertices; ++i) box.extend(Eigen::Vector3f(m->mVertices[i].x, m->mVertices[i].y, m->mVertices[i].z));
        }
        EXPECT_EQ(faces, model.triangles());
        if (std::string(name) == "stl" || std::string(name) == "obj" || std::string(name) == "dae") {
            EXPECT_EQ(vertices, 3 * model.triangles());  // assimp reads these back one vertex per corner
        } else {
            EXPECT_EQ(vertices, model.positions.size());
        }
        // Room A is 6 x 5 m and 2.6 m high: the height is y in the Y-up formats, z in STL.
        const int up = mesh_format_is_y_up(format) ? 1 : 2;
        EXPECT_GT(box.sizes()[up], 2.3f);
        EXPECT_LT(box.sizes()[up], 2.9f);
        EXPECT_GT(box.sizes()[up == 1 ? 2 : 1], 4.5f);
        if (std::string(name) == "glb") {
            EXPECT_TRUE(colors);
        }
        if (std::string(name) == "gltf") {
            // One file: the buffer is in it (a data URI), not in a .bin beside it.
            EXPECT_TRUE(colors);
            EXPECT_FALSE(std::filesystem::exists(dir / "model.bin"));
        }
        if (std::string(name) == "obj") {
            // The MTL names the texture beside it; each triangle's corners sample its color.
            ASSERT_EQ(s->mNumMeshes, 1u);
            const aiMesh* m = s->mMeshes[0];
            ASSERT_NE(m->mTextureCoords[0], nullptr);
            aiString texture;
            ASSERT_EQ(s->mMaterials[m->mMaterialIndex]->GetTexture(aiTextureType_DIFFUSE, 0, &texture), aiReturn_SUCCESS);
            EXPECT_STREQ(texture.C_Str(), "model.png");
            const cv::Mat picture = cv::imread((dir / texture.C_Str()).string());
            ASSERT_FALSE(picture.empty());
            for (unsigned int f = 0; f < m->mNumFaces; f += 997) {
                const aiVector3D uv = m->mTextureCoords[0][m->mFaces[f].mIndices[0]];
                const int x = static_cast<int>(uv.x * picture.cols), y = static_cast<int>((1.0f - uv.y) * picture.rows);
                const cv::Vec3b texel = picture.at<cv::Vec3b>(y, x);
                const Eigen::Vector3f c = (model.colors[model.indices[3 * f]] + model.colors[model.indices[3 * f + 1]] +
                                           model.colors[model.indices[3 * f + 2]]) / 3.0f * 255.0f;
                EXPECT_NEAR(texel[2], c.x(), 1.0) << "face " << f;
                EXPECT_NEAR(texel[0], c.z(), 1.0) << "face " << f;
            }
        }
    }
    // Points: ply and pcd as before; bad input exits 2 naming the problem.
    EXPECT_EQ(testing::station("export " + kSession.string() + " --format pcd --out " + (dir / "p.pcd").string()).exit_code, 0);
    const auto wrong_extension = testing::station("export " + kSession.string() + " --format glb --out " + (dir / "m.gltf").string());
    EXPECT_EQ(wrong_extension.exit_code, 2);
    EXPECT_NE(wrong_extension.output.find("needs a .glb file"), std::string::npos) << wrong_extension.output;
    EXPECT_EQ(testing::station("export " + kSession.string() + " --format fbx --out " + (dir / "m.fbx").string()).exit_code, 2);
    EXPECT_EQ(testing::station("export " + (dir / "none").string() + " --format glb --out " + (dir / "n.glb").string()).exit_code, 2);
}

TEST(Export, GlbAndGltfPassTheKhronosValidator) {
    // node and the validator come from scripts/setup.sh test (tests/js, npm).
    const auto dir = testing::temp_dir("export_validator");
    for (const char* name : {"glb", "gltf"}) {
        SCOPED_TRACE(name);
        const auto path = dir / (std::string("model.") + name);
        const auto run = testing::station("export " + kSession.string() + " --format " + name + " --out " + path.string());
        ASSERT_EQ(run.exit_code, 0) << run.output;
        const auto validated = testing::run_shell("node " + std::string(NBV_JS_TOOLS_DIR) + "/validate_gltf.js " + path.string() + " 2>&1");
        const std::string& report = validated.output;
        EXPECT_EQ(validated.exit_code, 0) << report << "(needs node and tests/js/node_modules: scripts/setup.sh test installs them)";
        EXPECT_NE(report.find("\"errors\":0"), std::string::npos) << report;
        std::printf("%s: %s", name, report.c_str());
    }
}

// The triangles in an exported model, or -1 when assimp cannot read it (missing, truncated).
long long triangles_in(const std::filesystem::path& path) {
    Assimp::Importer importer;
    const aiScene* s = importer.ReadFile(path.string(), 0);
    if (!s) return -1;
    long long faces = 0;
    for (unsigned int k = 0; k < s->mNumMeshes; ++k) faces += s->mMeshes[k]->mNumFaces;
    return faces;
}

// Whether a run has begun to write `path` (or its scratch folder beside it) since `before`.
bool writing_began(const std::filesystem::path& path, std::filesystem::file_time_type before) {
    std::error_code ec;
    std::string hidden = path.filename().string();
    hidden.insert(0, 1, '.').append(".partial");
    const auto scratch = path.parent_path() / hidden;
    const auto now = std::filesystem::last_write_time(path, ec);
    return std::filesystem::exists(scratch, ec) || ec || now != before;
}

// `station export` killed (SIGKILL) while it writes, 0 to 80 ms after it began, over an earlier
// export: after each kill the target is the earlier export or the new one, whole; what a killed
// run leaves beside it is only its .NAME.partial, and the next run removes that.
TEST(Export, AKilledExportLeavesTheEarlierOneWholeAndTheNextRunTidies) {
    const auto dir = testing::temp_dir("export_killed");
    for (const char* name : {"glb", "gltf", "obj"}) {
        SCOPED_TRACE(name);
        const auto path = dir / (std::string("model.") + name);
        const std::string args = "export " + kSession.string() + " --format " + name + " --out " + path.string();
        ASSERT_EQ(testing::station(args).exit_code, 0);
        const long long later = triangles_in(path);
        std::vector<std::string> argv = {NBV_STATION_EXE, "export", kSession.string(), "--format", name, "--out", path.string()};
        std::vector<char*> raw;
        for (std::string& a : argv) raw.push_back(a.data());
        raw.push_back(nullptr);
        for (const int after_ms : {0, 1, 5, 20, 80}) {
            ASSERT_EQ(testing::station(args + " --merge 0.08").exit_code, 0);  // the earlier export
            const long long earlier = triangles_in(path);
            ASSERT_GT(earlier, 0);
            ASSERT_NE(earlier, later);
            const auto before = std::filesystem::last_write_time(path);
            pid_t pid = 0;  // the run to kill writes the later export
            ASSERT_EQ(posix_spawn(&pid, NBV_STATION_EXE, nullptr, nullptr, raw.data(), environ), 0);
            int status = 0;
            bool ended = false;
            while (!(ended = waitpid(pid, &status, WNOHANG) == pid) && !writing_began(path, before)) {
                std::this_thread::sleep_for(std::chrono::microseconds(200));
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
            kill(pid, SIGKILL);
            if (!ended) waitpid(pid, &status, 0);
            const long long now = triangles_in(path);
            EXPECT_TRUE(now == earlier || now == later) << "killed " << after_ms << " ms into writing: " << now << " triangles";
            for (const auto& entry : std::filesystem::directory_iterator(dir)) {
                const std::string f = entry.path().filename().string();
                EXPECT_TRUE(f.rfind("model.", 0) == 0 || f == ".model." + std::string(name) + ".partial") << f;
            }
        }
        ASSERT_EQ(testing::station(args).exit_code, 0);
        EXPECT_FALSE(std::filesystem::exists(dir / (".model." + std::string(name) + ".partial")));
    }
}

// A session whose image is a directory, a FIFO or a loop of symbolic links: review, render and
// export exit 2 naming it (before: std::bad_alloc, a filesystem_error, or a wait for ever); so
// does a summary.json that is a FIFO.
TEST(Export, ASessionFileThatIsNoFileExitsWith2NamingIt) {
    const auto dir = testing::temp_dir("export_special");
    struct Case {
        const char* kind;
        std::function<void(const std::filesystem::path&)> make;
        const char* expected;
    };
    const std::vector<Case> cases = {
        {"directory", [](const std::filesystem::path& p) { std::filesystem::create_directory(p); }, "a directory, not a file"},
        {"fifo", [](const std::filesystem::path& p) { ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0); }, "not a regular file"},
        {"loop", [](const std::filesystem::path& p) { std::filesystem::create_symlink(p.filename(), p); },
         "cannot open the file: a loop of symbolic links"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.kind);
        const auto session = dir / c.kind;
        std::filesystem::copy(kSession, session, std::filesystem::copy_options::recursive);
        const auto image = session / "images" / "scan001.ply";
        std::filesystem::remove(image);
        c.make(image);
        for (const std::string& command : {"review " + session.string() + " --out " + (dir / "r.png").string(),
                                          "render " + session.string() + " --out " + (dir / "v.png").string(),
                                          "export " + session.string() + " --format ply --out " + (dir / "m.ply").string()}) {
            SCOPED_TRACE(command);
            const auto run = testing::station(command);
            EXPECT_EQ(run.exit_code, 2) << run.output;
            EXPECT_NE(run.output.find("scan001.ply: " + std::string(c.expected)), std::string::npos) << run.output;
        }
    }
    const auto session = dir / "summary_fifo";
    std::filesystem::copy(kSession, session, std::filesystem::copy_options::recursive);
    std::filesystem::remove(session / "summary.json");
    ASSERT_EQ(::mkfifo((session / "summary.json").c_str(), 0600), 0);
    for (const std::string& command : {"review " + session.string() + " --out " + (dir / "r.png").string(),
                                      "render " + session.string() + " --out " + (dir / "v.png").string()}) {
        SCOPED_TRACE(command);
        const auto run = testing::station(command);
        EXPECT_EQ(run.exit_code, 2) << run.output;
        EXPECT_NE(run.output.find("summary.json: not a regular file"), std::string::npos) << run.output;
    }
}

}  // namespace
}  // namespace nbv::station
