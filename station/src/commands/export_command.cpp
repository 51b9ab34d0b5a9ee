// `station export`: a session's model as a mesh through assimp (glb, gltf, obj, dae, stl: the
// images' triangles merged by vertex clustering) or as points (ply, pcd: every point with its
// normal, color and remission).
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli_support.hpp"
#include "commands/command_files.hpp"
#include "commands/session_commands.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "render/mesh_export.hpp"
#include "render/session_scene.hpp"

namespace nbv::station {
namespace {

struct ExportArguments {
    std::string session, format = "ply", out;
    double merge_m = 0.04;
    bool vertex_colors = false;
};

int run_export(const ExportArguments& args) {
    const auto begin = std::chrono::steady_clock::now();
    const std::filesystem::path out = args.out;
    check_output_path(out);
    const bool points = args.format == "ply" || args.format == "pcd";
    const std::string extension = points ? "." + args.format : mesh_format_extension(mesh_format_from_name(args.format));
    if (out.extension() != extension) {
        throw InputError("--out '" + args.out + "': the " + args.format + " format needs a " + extension + " file");
    }
    const SessionContents session = open_session(args.session, "session");
    std::string what;
    if (points) {
        const ScanMesh model = drivers::session_model_points(session.images);
        try {
            drivers::write_scan(out, model, Eigen::Isometry3d::Identity());
        } catch (const drivers::FileError& e) {
            throw InputError(e.what());
        }
        what = std::to_string(model.size()) + " points";
    } else {
        SessionSceneOptions options;
        options.cluster_cell_m = args.merge_m;
        options.textures = !args.vertex_colors;
        const Scene scene = session_scene(session, options);
        if (scene.meshes.empty() && scene.textured.empty()) throw InputError(args.session + ": the session's images have no triangles to export");
        const ColoredMesh model = scene.meshes.empty() ? ColoredMesh{} : scene.meshes.front();
        try {
            export_mesh(model, scene.textured, mesh_format_from_name(args.format), out);
        } catch (const std::runtime_error& e) {
            throw InputError(e.what());
        }
        std::size_t textured = 0;
        for (const TexturedMesh& t : scene.textured) textured += t.triangles();
        what = std::to_string(model.triangles() + textured) + " triangles (" + std::to_string(textured) + " textured from " +
               std::to_string(scene.textured.size()) + " pictures)" +
               (args.merge_m > 0 ? ", merged in " + std::to_string(args.merge_m) + " m cubes" : "");
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    std::printf("wrote %s: %s of %zu images, metres, %s, %.2f s\n", out.string().c_str(), what.c_str(),
                session.images.size(),
                points || !mesh_format_is_y_up(mesh_format_from_name(args.format)) ? "Z up (the map frame)"
                                                                                   : "Y up (map x, z, -y)",
                seconds);
    return kExitOk;
}

}  // namespace

void register_export_command(CLI::App& app, std::function<int()>& run) {
    auto args = std::make_shared<ExportArguments>();
    CLI::App* cmd = app.add_subcommand("export", "Write a session's registered model: a mesh or its points, world frame");
    cmd->add_option("session", args->session, "The session folder")->required();
    cmd->add_option("--format", args->format,
                    "glb, gltf (glTF 2, Y up), obj, dae (Y up), stl (binary, Z up): the images' triangles with "
                    "vertex colors, through assimp; ply, pcd: all points with normals (zero where unknown: a point in "
                    "no triangle), colors and remission "
                    "(default ply)")
        ->check(CLI::IsMember({"glb", "gltf", "obj", "dae", "stl", "ply", "pcd"}));
    cmd->add_option("--out", args->out, "Output file, with the format's extension")->required();
    cmd->add_flag("--vertex-colors", args->vertex_colors,
                  "Meshes: colour every triangle by its corners' colours instead of texturing the triangles an image's "
                  "camera picture shows with the picture (glb and gltf embed the pictures, obj writes them beside "
                  "it, dae takes their colours at the corners)");
    cmd->add_option("--merge", args->merge_m,
                    "Meshes: merge the images' triangles by vertex clustering in cubes of this side, metres "
                    "(default 0.04; 0 keeps every triangle of every image)")
        ->check(CLI::NonNegativeNumber);
    cmd->callback([&run, args] { run = [args] { return run_export(*args); }; });
}

}  // namespace nbv::station
