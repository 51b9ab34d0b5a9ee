#include "commands/camera_commands.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "cli_support.hpp"
#include "nbv/drivers/camera/camera_intrinsics.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/engine/acquisition/camera_calibration.hpp"
#include "robot_options.hpp"

namespace nbv::station {
namespace {

struct IntrinsicsArguments {
    std::vector<std::string> images;
    std::string board = "9x6";
    double square_m = 0.025;
    std::string out;
};

int run_intrinsics(const IntrinsicsArguments& args) {
    int columns = 0, rows = 0;
    if (std::sscanf(args.board.c_str(), "%dx%d", &columns, &rows) != 2) {
        throw InputError("--board: inner corners as COLUMNSxROWS (9x6), not '" + args.board + "'");
    }
    std::vector<std::filesystem::path> images;
    for (const std::string& a : args.images) {
        if (std::filesystem::is_directory(a)) {
            for (const auto& e : std::filesystem::directory_iterator(a)) {
                const std::string ext = e.path().extension().string();
                if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") images.push_back(e.path());
            }
        } else {
            images.emplace_back(a);
        }
    }
    std::sort(images.begin(), images.end());
    check_output_path(args.out);
    spdlog::info("chessboard calibration over {} images, {}x{} inner corners {} m apart", images.size(), columns, rows,
                 args.square_m);
    drivers::ChessboardCalibration c;
    try {
        c = drivers::calibrate_chessboard(images, columns, rows, args.square_m);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
    }
    for (const std::string& name : c.refused) spdlog::warn("no board found in {}", name);
    drivers::write_camera_intrinsics(args.out, c.intrinsics, c.rms_px);
    const PinholeCamera& p = c.intrinsics.pinhole;
    std::printf("camera %d x %d: focal %.2f / %.2f px, centre %.2f / %.2f px, %zu distortion terms; corners' RMS %.3f px"
                " over %d images (%zu without a board)\nwrote %s\n",
                p.width_px, p.height_px, p.fx_px, p.fy_px, p.cx_px, p.cy_px, c.intrinsics.distortion.size(), c.rms_px,
                c.images_used, c.refused.size(), args.out.c_str());
    return kExitOk;
}

struct ExtrinsicArguments {
    std::string robot;
    std::vector<std::string> pairs;
    std::string images;  ///< a folder of NAME.ply + NAME.png (or .jpg) pairs
    std::string session; ///< a session: its images/ and the robot file it used
    std::string guess;   ///< X,Y,Z,ROLL,PITCH,YAW
    std::string out;
};

/// The pairs of a folder: each NAME.ply with the NAME.png (or NAME.jpg) beside it, by name.
std::vector<std::string> folder_pairs(const std::string& folder) {
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec)) throw InputError("--images: '" + folder + "' is not a folder");
    std::vector<std::string> pairs;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        const std::filesystem::path p = entry.path();
        if (p.extension() != ".ply") continue;
        for (const char* extension : {".png", ".jpg"}) {
            std::filesystem::path image = p;
            image.replace_extension(extension);
            if (std::filesystem::exists(image)) {
                pairs.push_back(p.string() + "," + image.string());
                break;
            }
        }
    }
    std::sort(pairs.begin(), pairs.end());
    if (pairs.empty()) throw InputError("'" + folder + "' holds no SCAN.ply with its SCAN.png or SCAN.jpg beside it");
    return pairs;
}

/// --guess: the camera at X,Y,Z in the scanner frame (metres: up, right, forward), turned by ROLL
/// about its optical axis, PITCH about its x (right) and YAW about its y (down), in degrees, from
/// looking straight along the scanner's axis.
Eigen::Isometry3d parse_guess(const std::string& text) {
    const std::vector<double> v = parse_number_list(text, 6, "--guess (X,Y,Z,ROLL,PITCH,YAW: metres in the scanner frame, degrees)");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    T.linear() = camera_axes_in_scanner() * Eigen::AngleAxisd(deg_to_rad(v[3]), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                 Eigen::AngleAxisd(deg_to_rad(v[4]), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                 Eigen::AngleAxisd(deg_to_rad(v[5]), Eigen::Vector3d::UnitY()).toRotationMatrix();
    return T;
}

CalibrationView read_pair(const std::string& pair, const PinholeCamera& camera) {
    const std::size_t comma = pair.find(',');
    if (comma == std::string::npos) throw InputError("--pair: SCAN.ply,IMAGE.png, not '" + pair + "'");
    const std::string scan_file = pair.substr(0, comma), image_file = pair.substr(comma + 1);
    drivers::RecordedScan scan;
    try {
        scan = drivers::read_ply(scan_file);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    if (scan.remission.size() != scan.points.size() || scan.triangles.empty()) {
        throw InputError(scan_file + ": needs triangles and intensity (station scan --frame sensor writes them)");
    }
    if (scan.T_map_scan && !scan.T_map_scan->isApprox(Eigen::Isometry3d::Identity(), 1e-9)) {
        throw InputError(scan_file + ": not in the scanner's frame (station scan --frame sensor)");
    }
    const cv::Mat gray = cv::imread(image_file, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw InputError(image_file + ": not a readable image");
    if (gray.cols != camera.width_px || gray.rows != camera.height_px) {
        throw InputError(image_file + ": " + std::to_string(gray.cols) + " x " + std::to_string(gray.rows) +
                         ", the robot's camera is " + std::to_string(camera.width_px) + " x " + std::to_string(camera.height_px));
    }
    CalibrationView view;
    view.mesh.vertices = scan.points;
    view.mesh.remission = scan.remission;
    for (const Eigen::Vector3i& t : scan.triangles) {
        view.mesh.triangles.push_back({static_cast<std::uint32_t>(t.x()), static_cast<std::uint32_t>(t.y()),
                                       static_cast<std::uint32_t>(t.z())});
    }
    view.image.width = gray.cols, view.image.height = gray.rows;
    view.image.value.resize(gray.total());
    for (std::size_t i = 0; i < gray.total(); ++i) view.image.value[i] = gray.data[i] / 255.0f;
    return view;
}

int run_extrinsic(const ExtrinsicArguments& args) {
    // A session's images with the robot file it used (--robot overrides it).
    RobotDescription robot = args.session.empty() ? load_robot(args.robot) : session_robot(args.robot, args.session);
    if (!args.out.empty()) check_output_path(args.out);
    if (args.pairs.empty() && args.images.empty() && args.session.empty()) {
        throw InputError("calibrate: give --pair SCAN.ply,IMAGE.png, --images FOLDER or --session SESSION");
    }
    std::vector<std::string> pairs = args.pairs;
    for (const std::string& folder :
         {args.images, args.session.empty() ? std::string() : (std::filesystem::path(args.session) / "images").string()}) {
        if (folder.empty()) continue;
        const std::vector<std::string> more = folder_pairs(folder);
        pairs.insert(pairs.end(), more.begin(), more.end());
    }
    if (!args.guess.empty()) robot.T_scanner_camera = parse_guess(args.guess);
    std::vector<CalibrationView> views;
    for (const std::string& pair : pairs) views.push_back(read_pair(pair, robot.camera));
    spdlog::info("calibrating the camera's mount over {} views from {} as the guess", views.size(),
                 args.guess.empty() ? "the robot file's" : "--guess");
    const CameraCalibrationResult r = calibrate_camera(views, robot.camera, robot.T_scanner_camera);
    if (r.points_used < 1000) {
        spdlog::error("only {} points of the scans fall into the images under the robot file's camera mount: are the "
                      "scans in the scanner's frame (station scan --frame sensor) and the mount near the truth?",
                      r.points_used);
        return kExitFailure;
    }
    RobotDescription calibrated = robot;
    calibrated.T_scanner_camera = r.T_scanner_camera;
    // The robot file's camera section with the new mount (the rest of the file as it was).
    const std::string text = drivers::robot_file_text(calibrated);
    const std::size_t from = text.find("camera:\n"), to = text.find("base:\n");
    const std::string section = text.substr(from, to - from);
    const Eigen::Vector3d moved = r.T_scanner_camera.translation() - robot.T_scanner_camera.translation();
    const double turned = Eigen::AngleAxisd(robot.T_scanner_camera.linear().transpose() * r.T_scanner_camera.linear()).angle();
    std::printf("camera mount over %zu views, %d points: remission / intensity correlation %.3f -> %.3f%s\n"
                "  moved %.1f mm and turned %.2f deg from the %s\n",
                views.size(), r.points_used, r.ncc_initial, r.ncc_final, r.converged ? "" : " (not converged)",
                1000 * moved.norm(), rad_to_deg(turned), args.guess.empty() ? "robot file's" : "guess");
    if (!constrained(r)) {
        // A plain wall, or one wall at one depth (a shift looks like a turn): no mount to write.
        const Eigen::Matrix<double, 6, 1>& w = r.weakest_direction;
        std::fprintf(stderr,
                     "the views do not constrain the camera's mount: along a shift (%.2f, %.2f, %.2f) with a turn (%.2f, %.2f, "
                     "%.2f) (scanner frame: up, right, forward; a turn as its displacement at 1 m) one sigma is %s; take views "
                     "of textured corners at several depths\n",
                     w[0], w[1], w[2], w[3], w[4], w[5],
                     std::isfinite(r.weakest_sigma) ? (std::to_string(static_cast<int>(std::lround(1000 * r.weakest_sigma))) + " mm").c_str()
                                                    : "unbounded");
        return kExitFailure;
    }
    std::printf("  one sigma: %.1f, %.1f, %.1f mm (up, right, forward) and %.3f, %.3f, %.3f deg (a lower bound: pixels "
                "counted as independent)\n%s",
                1000 * r.sigma[0], 1000 * r.sigma[1], 1000 * r.sigma[2], rad_to_deg(r.sigma[3]), rad_to_deg(r.sigma[4]),
                rad_to_deg(r.sigma[5]), section.c_str());
    if (!args.out.empty()) {
        drivers::write_file_atomically(args.out, "# station calibrate: the camera section for the robot file\n" + section);
        std::printf("wrote %s\n", args.out.c_str());
    }
    return r.ncc_final > r.ncc_initial || r.converged ? kExitOk : kExitFailure;
}

}  // namespace

void register_camera_commands(CLI::App& app, std::function<int()>& run) {
    auto in = std::make_shared<IntrinsicsArguments>();
    CLI::App* cmd = app.add_subcommand(
        "calibrate-intrinsics",
        "The camera's intrinsics (focal lengths, centre, lens distortion) from images of a chessboard, by OpenCV's "
        "calibration; written as OpenCV YAML (docs/ACQUISITION.md)");
    cmd->add_option("--images", in->images, "Images of the board (PNG or JPEG), or folders of them")->required();
    cmd->add_option("--board", in->board, "The board's inner corners, COLUMNSxROWS (default 9x6)");
    cmd->add_option("--square-m", in->square_m, "The squares' size in metres (default 0.025)")->check(CLI::PositiveNumber);
    cmd->add_option("--out", in->out, "The intrinsics file to write (OpenCV YAML)")->required();
    cmd->callback([&run, in] { run = [in] { return run_intrinsics(*in); }; });

    auto ex = std::make_shared<ExtrinsicArguments>();
    cmd = app.add_subcommand(
        "calibrate",
        "The camera's mount on the scanner (paper, section II.B): from the robot file's as a guess, the mount whose "
        "projection of the scans' remission best correlates with the images' intensity; prints the robot file's "
        "camera section");
    add_robot_option(*cmd, ex->robot);
    cmd->add_option("--pair", ex->pairs,
                    "A scan in the scanner's frame with intensity (station scan --frame sensor) and the camera image taken "
                    "with it: SCAN.ply,IMAGE.png; repeat for more views (corners at several depths tell a shift from a turn)");
    cmd->add_option("--images", ex->images, "A folder of such pairs: each SCAN.ply with its SCAN.png (or .jpg) beside it");
    cmd->add_option("--session", ex->session,
                    "An explored session's images (images/NAME.ply with the camera's picture NAME.jpg the mission keeps "
                    "beside it), with the robot file the session used unless --robot is given");
    cmd->add_option("--guess", ex->guess,
                    "The mount to start from instead of the robot file's: X,Y,Z in metres in the scanner frame (up, right, "
                    "forward), ROLL,PITCH,YAW in degrees about the camera's optical axis, its x (right) and its y (down), "
                    "from looking along the scanner's axis");
    cmd->add_option("--out", ex->out,
                    "Also write the camera section to this file (not where the views do not constrain the mount: exit 1)");
    cmd->callback([&run, ex] { run = [ex] { return run_extrinsic(*ex); }; });
}

}  // namespace nbv::station
