#include "render/session_scene.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "nbv/drivers/io/grid_files.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "render/session_model.hpp"
#include "render/session_ratings.hpp"

namespace nbv::station {
namespace {

// The doors and the driven paths summary.json records.
void read_summary(const std::filesystem::path& file, SessionContents& s) {
    const std::optional<std::string> text = drivers::read_optional_file(file);
    if (!text) return;
    SessionSummary summary = parse_session_summary(*text, file.string());
    s.doors = std::move(summary.doors);
    s.paths = std::move(summary.paths);
}

// grid.yaml's resolution and origin, and the attribute picture beside it.
GridPicture read_grid(const std::filesystem::path& dir) {
    GridPicture g;
    const std::filesystem::path yaml = dir / "grid.yaml", picture = dir / "grid_attributes.png", map = dir / "grid.png";
    const std::optional<std::string> text = drivers::read_optional_file(yaml);
    if (!text || !std::filesystem::exists(picture)) return g;
    const GridYaml placed = parse_grid_yaml(*text, yaml.string());
    g.bgr = cv::imread(picture.string(), cv::IMREAD_COLOR);
    const cv::Mat cells = cv::imread(map.string(), cv::IMREAD_GRAYSCALE);
    if (g.bgr.empty() || cells.empty() || cells.cols < 1) {
        throw drivers::FileError(picture.string() + " or " + map.string() + ": not a readable PNG");
    }
    // grid_attributes.png may draw each cell as several pixels.
    g.metres_per_pixel = placed.resolution_m * cells.cols / g.bgr.cols;
    g.origin = placed.origin;
    return g;
}

// images/NAME.jpg of each image, where there is one.
std::vector<std::shared_ptr<const RgbImage>> read_pictures(const std::filesystem::path& dir, const std::vector<drivers::SessionImage>& images) {
    std::vector<std::shared_ptr<const RgbImage>> pictures;
    for (const drivers::SessionImage& image : images) {
        const std::filesystem::path file = dir / (image.scan.name + ".jpg");
        if (!std::filesystem::exists(file)) {
            pictures.push_back(nullptr);
            continue;
        }
        const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
        if (bgr.empty()) throw drivers::FileError(file.string() + ": not a readable JPEG");
        auto picture = std::make_shared<RgbImage>();
        picture->width = bgr.cols, picture->height = bgr.rows;
        picture->rgb.resize(static_cast<std::size_t>(bgr.cols) * bgr.rows * 3);
        cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, picture->rgb.data());
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        pictures.push_back(std::move(picture));
    }
    return pictures;
}

// The heat map blended over the grid picture, arrows every 0.5 m, the next view in cyan.
template <class ToPixel>
void draw_ratings_2d(cv::Mat& out, const SessionRatings& r, const ToPixel& px) {
    const ViewRatings& v = r.ratings;
    float best = 0.0f;
    for (float g : v.rating) best = std::max(best, g);
    if (best <= 0.0f) return;
    const int every = std::max(1, static_cast<int>(std::lround(0.5 / r.grid.config().cell_m)));
    const cv::Rect frame(0, 0, out.cols, out.rows);
    for (int row = 0; row < v.rows; ++row) {
        for (int col = 0; col < v.cols; ++col) {
            const float g = v.at(col, row);
            if (g < 0) continue;
            const Eigen::Vector2d c = r.grid.cell_center(col, row);
            const double h = 0.5 * r.grid.config().cell_m;
            const cv::Rect box = cv::Rect(px(c.x() - h, c.y() + h), px(c.x() + h, c.y() - h)) & frame;
            if (box.area() == 0) continue;
            const Eigen::Vector3f color = heat_color(g / best) * 255.0f;
            cv::Mat area = out(box);
            cv::addWeighted(area, 0.35, cv::Mat(box.size(), CV_8UC3, cv::Scalar(color.z(), color.y(), color.x())), 0.65, 0.0, area);
        }
    }
    for (int row = 0; row < v.rows; row += every) {
        for (int col = 0; col < v.cols; col += every) {
            const float g = v.at(col, row);
            if (g < 0) continue;
            const Eigen::Vector2d c = r.grid.cell_center(col, row);
            const double yaw = v.yaw_rad[v.index(col, row)], length = 0.1 + 0.25 * g / best;
            cv::arrowedLine(out, px(c.x(), c.y()), px(c.x() + length * std::cos(yaw), c.y() + length * std::sin(yaw)),
                            {245, 245, 245}, 1, cv::LINE_AA, 0, 0.3);
        }
    }
    if (r.next_view) {
        const Proposal& p = *r.next_view;
        for (std::size_t k = 1; k < p.waypoints.size(); ++k) {
            cv::line(out, px(p.waypoints[k - 1].x(), p.waypoints[k - 1].y()), px(p.waypoints[k].x(), p.waypoints[k].y()),
                     {242, 242, 26}, 2, cv::LINE_AA);
        }
        const Eigen::Vector2d tip = p.goal.translation() + 0.8 * Eigen::Vector2d(std::cos(p.goal.yaw_rad), std::sin(p.goal.yaw_rad));
        cv::arrowedLine(out, px(p.goal.x_m, p.goal.y_m), px(tip.x(), tip.y()), {242, 242, 26}, 3, cv::LINE_AA, 0, 0.3);
    }
}

}  // namespace

SessionContents load_session_contents(const std::filesystem::path& session) {
    SessionContents s;
    s.images = drivers::read_session_images(session);
    read_summary(session / "summary.json", s);
    s.grid = read_grid(session);
    s.robot = drivers::read_session_robot(session);
    s.pictures = read_pictures(session / "images", s.images);
    return s;
}

std::vector<DrivenPath> robot_path(const SessionContents& session) {
    if (!session.paths.empty()) return session.paths;
    DrivenPath through_poses;
    through_poses.completed = true;
    for (const Eigen::Vector3d& p : robot_poses(session)) through_poses.waypoints.push_back(p.head<2>());
    if (through_poses.waypoints.size() < 2) return {};
    return {through_poses};
}

std::vector<Eigen::Vector3d> robot_poses(const SessionContents& session) {
    std::vector<Eigen::Vector3d> out;
    const Eigen::Isometry3d T_scanner_robot = session.robot.T_robot_scanner.inverse();
    for (const auto& image : session.images) {
        const Eigen::Isometry3d T = image.pose.T_map_scan * T_scanner_robot;
        const Eigen::Vector3d forward = T.linear().col(0);
        out.emplace_back(T.translation().x(), T.translation().y(), std::atan2(forward.y(), forward.x()));
    }
    return out;
}

SessionSceneOptions default_view_options(bool from_outside) {
    SessionSceneOptions o;
    o.cluster_cell_m = 0.04;
    o.cut_height_m = from_outside ? 1.9 : 0.0;
    return o;
}

Scene session_scene(const SessionContents& session, const SessionSceneOptions& options) {
    Scene scene;
    SessionModelOptions model_options;
    model_options.points = options.points, model_options.textures = options.textures;
    model_options.cut_z_m = options.cut_height_m > 0 ? options.floor_z_m + options.cut_height_m : 0.0;
    model_options.cluster_cell_m = options.cluster_cell_m;
    SessionModel model = session_model(session.images, session.pictures, session.robot, model_options);
    if (!model.colored.indices.empty()) scene.meshes.push_back(std::move(model.colored));
    scene.textured = std::move(model.textured);
    if (!model.points.positions.empty()) scene.points.push_back(std::move(model.points));

    // The robot: its path through the image poses, an arrow at each.
    const float z = static_cast<float>(options.floor_z_m) + 0.03f;
    LineSet robot;
    const Eigen::Vector3f path_color(1.0f, 0.85f, 0.1f), pose_color(1.0f, 0.3f, 0.9f);
    const Eigen::Vector3f failed_color(0.95f, 0.2f, 0.2f);
    for (const DrivenPath& path : robot_path(session)) {
        for (std::size_t k = 1; k < path.waypoints.size(); ++k) {
            const Eigen::Vector2f a = path.waypoints[k - 1].cast<float>(), b = path.waypoints[k].cast<float>();
            robot.add({a.x(), a.y(), z}, {b.x(), b.y(), z}, path.completed ? path_color : failed_color);
        }
    }
    const std::vector<Eigen::Vector3d> poses = robot_poses(session);
    for (std::size_t k = 0; k < poses.size(); ++k) {
        const Eigen::Vector3f p(static_cast<float>(poses[k].x()), static_cast<float>(poses[k].y()), z);
        const Eigen::Vector3f f(std::cos(static_cast<float>(poses[k].z())), std::sin(static_cast<float>(poses[k].z())), 0.0f);
        const Eigen::Vector3f l(-f.y(), f.x(), 0.0f);
        const Eigen::Vector3f tip = p + 0.4f * f;
        const Eigen::Vector3f& color = drivers::in_model(session.images[k]) ? pose_color : failed_color;
        robot.add(p, tip, color);
        robot.add(tip, tip - 0.15f * f + 0.1f * l, color);
        robot.add(tip, tip - 0.15f * f - 0.1f * l, color);
    }
    // Doors: a bar across the opening at the floor and a post at each side, green when used.
    for (const SessionDoor& d : session.doors) {
        const Eigen::Vector3f color = d.used ? Eigen::Vector3f(0.1f, 0.9f, 0.2f) : Eigen::Vector3f(1.0f, 0.5f, 0.0f);
        const Eigen::Vector2f across(-std::sin(static_cast<float>(d.crossing_yaw_rad)), std::cos(static_cast<float>(d.crossing_yaw_rad)));
        const Eigen::Vector2f c = d.position.cast<float>();
        const Eigen::Vector2f a = c - 0.5f * static_cast<float>(d.width_m) * across, b = c + 0.5f * static_cast<float>(d.width_m) * across;
        robot.add({a.x(), a.y(), z}, {b.x(), b.y(), z}, color);
        robot.add({a.x(), a.y(), z}, {a.x(), a.y(), z + 2.0f}, color);
        robot.add({b.x(), b.y(), z}, {b.x(), b.y(), z + 2.0f}, color);
    }
    if (!robot.positions.empty()) scene.lines.push_back(std::move(robot));

    if (options.grid_overlay && !session.grid.empty()) {
        // One quad per pixel that is not unknown, just above the floor.
        ColoredMesh overlay;
        const GridPicture& g = session.grid;
        const cv::Vec3b unknown(128, 128, 128);
        const float s = static_cast<float>(g.metres_per_pixel), zo = static_cast<float>(options.floor_z_m) + 0.02f;
        for (int row = 0; row < g.bgr.rows; ++row) {
            for (int col = 0; col < g.bgr.cols; ++col) {
                const cv::Vec3b v = g.bgr.at<cv::Vec3b>(row, col);
                if (v == unknown) continue;
                const float x = static_cast<float>(g.origin.x()) + col * s;
                const float y = static_cast<float>(g.origin.y()) + (g.bgr.rows - 1 - row) * s;
                const std::uint32_t base = static_cast<std::uint32_t>(overlay.positions.size());
                const Eigen::Vector3f color(v[2] / 255.0f, v[1] / 255.0f, v[0] / 255.0f);
                for (const auto& [dx, dy] : {std::pair{0.0f, 0.0f}, {s, 0.0f}, {s, s}, {0.0f, s}}) {
                    overlay.positions.emplace_back(x + dx, y + dy, zo);
                    overlay.colors.push_back(color);
                }
                overlay.indices.insert(overlay.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
            }
        }
        if (!overlay.indices.empty()) scene.meshes.push_back(std::move(overlay));
    }
    return scene;
}

cv::Mat grid_view(const SessionContents& session, cv::Size size, const SessionRatings* ratings) {
    cv::Mat out(size, CV_8UC3, cv::Scalar(38, 33, 31));
    const int legend_w = std::min(200, size.width / 4);
    const cv::Rect map_area(8, 8, size.width - legend_w - 24, size.height - 16);
    if (session.grid.empty() || map_area.width < 16 || map_area.height < 16) {
        cv::putText(out, "no grid in this session", {20, size.height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {220, 220, 220}, 1, cv::LINE_AA);
        return out;
    }
    // The known part of the grid and a metre around it.
    GridPicture g = session.grid;
    {
        cv::Mat known;
        cv::inRange(g.bgr, cv::Scalar(128, 128, 128), cv::Scalar(128, 128, 128), known);
        cv::bitwise_not(known, known);
        const cv::Rect box = cv::boundingRect(known);
        if (box.area() > 0) {
            const int margin = static_cast<int>(std::lround(1.0 / g.metres_per_pixel));
            const cv::Rect crop = (box + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin)) & cv::Rect(0, 0, g.bgr.cols, g.bgr.rows);
            // The picture's lower-left corner moves with the crop (rows count from the top).
            g.origin += g.metres_per_pixel * Eigen::Vector2d(crop.x, g.bgr.rows - (crop.y + crop.height));
            g.bgr = g.bgr(crop).clone();
        }
    }
    const double scale = std::min(static_cast<double>(map_area.width) / g.bgr.cols, static_cast<double>(map_area.height) / g.bgr.rows);
    cv::Mat scaled;
    cv::resize(g.bgr, scaled, cv::Size(), scale, scale, cv::INTER_NEAREST);
    const cv::Point offset(map_area.x + (map_area.width - scaled.cols) / 2, map_area.y + (map_area.height - scaled.rows) / 2);
    scaled.copyTo(out(cv::Rect(offset, scaled.size())));
    // Map (x, y) to picture pixels: north up.
    const auto px = [&](double x, double y) {
        const double col = (x - g.origin.x()) / g.metres_per_pixel, row = g.bgr.rows - (y - g.origin.y()) / g.metres_per_pixel;
        return cv::Point(offset.x + static_cast<int>(std::lround(col * scale)), offset.y + static_cast<int>(std::lround(row * scale)));
    };
    if (ratings) draw_ratings_2d(out, *ratings, px);
    for (const DrivenPath& path : robot_path(session)) {
        for (std::size_t k = 1; k < path.waypoints.size(); ++k) {
            cv::line(out, px(path.waypoints[k - 1].x(), path.waypoints[k - 1].y()), px(path.waypoints[k].x(), path.waypoints[k].y()),
                     path.completed ? cv::Scalar(26, 217, 255) : cv::Scalar(51, 51, 242), 2, cv::LINE_AA);
        }
    }
    const std::vector<Eigen::Vector3d> poses = robot_poses(session);
    for (const Eigen::Vector3d& p : poses) {
        const cv::Point a = px(p.x(), p.y()), b = px(p.x() + 0.4 * std::cos(p.z()), p.y() + 0.4 * std::sin(p.z()));
        cv::circle(out, a, 3, {230, 77, 255}, cv::FILLED, cv::LINE_AA);
        cv::arrowedLine(out, a, b, {230, 77, 255}, 1, cv::LINE_AA, 0, 0.35);
    }
    for (const SessionDoor& d : session.doors) {
        const Eigen::Vector2d across(-std::sin(d.crossing_yaw_rad), std::cos(d.crossing_yaw_rad));
        const Eigen::Vector2d a = d.position - 0.5 * d.width_m * across, b = d.position + 0.5 * d.width_m * across;
        const cv::Scalar color = d.used ? cv::Scalar(51, 230, 26) : cv::Scalar(0, 128, 255);
        cv::line(out, px(a.x(), a.y()), px(b.x(), b.y()), color, 3, cv::LINE_AA);
    }
    // The legend: the attribute colors, then the drawn things.
    // Entries 22 px apart where the height allows, closer (and smaller) where it does not.
    const int entries = static_cast<int>(drivers::grid_attribute_legend().size()) + 6 + (ratings ? 4 : 0);
    const int step = std::clamp((size.height - 24) / (entries + 1), 10, 22);
    const double text_scale = 0.45 * step / 22.0;
    const int box = std::max(6, step * 14 / 22);
    int y = step + 2;
    const int x = size.width - legend_w - 8;
    const auto entry = [&](const cv::Scalar& color, const std::string& name) {
        cv::rectangle(out, {x, y - box + 3}, {x + box, y + 3}, color, cv::FILLED);
        cv::rectangle(out, {x, y - box + 3}, {x + box, y + 3}, {90, 90, 90}, 1);
        cv::putText(out, name, {x + box + 8, y}, cv::FONT_HERSHEY_SIMPLEX, text_scale, {230, 230, 230}, 1, cv::LINE_AA);
        y += step;
    };
    for (const auto& e : drivers::grid_attribute_legend()) entry(cv::Scalar(e.bgr[0], e.bgr[1], e.bgr[2]), e.name);
    entry({51, 230, 26}, "door, used");
    entry({0, 128, 255}, "door, unused");
    entry({26, 217, 255}, "robot path");
    entry({51, 51, 242}, "path not completed");
    entry({230, 77, 255}, "image pose");
    if (ratings) {
        entry({140, 38, 26}, "rating G: low");
        entry({26, 217, 242}, "rating G: middle");
        entry({26, 38, 230}, "rating G: high");
        entry({242, 242, 26}, "next view");
    }
    const double metres = 1.0;  // a scale bar
    const cv::Point bar_a(x, y - step / 3), bar_b(x + static_cast<int>(std::lround(metres / g.metres_per_pixel * scale)), y - step / 3);
    cv::line(out, bar_a, bar_b, {230, 230, 230}, 2);
    cv::putText(out, "1 m", {bar_b.x + 6, y}, cv::FONT_HERSHEY_SIMPLEX, text_scale, {230, 230, 230}, 1, cv::LINE_AA);
    return out;
}

}  // namespace nbv::station
