#include "nbv/drivers/io/grid_files.hpp"

#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "nbv/drivers/io/scan_files.hpp"

namespace nbv::drivers {

void write_grid_map(const std::filesystem::path& dir, const AttributedGrid& grid, const std::string& stem) {
    cv::Mat image(std::max(grid.rows(), 1), std::max(grid.cols(), 1), CV_8UC1, cv::Scalar(205));
    for (int r = 0; r < grid.rows(); ++r) {
        for (int c = 0; c < grid.cols(); ++c) {
            const GridCell& cell = grid.at(c, r);
            std::uint8_t value = 205;
            if (grid.has_low_obstacle(c, r)) value = 0;
            else if (cell.is_ground) value = 254;
            image.at<std::uint8_t>(grid.rows() - 1 - r, c) = value;  // row 0 is the top (north)
        }
    }
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", image, png)) throw FileError((dir / (stem + ".png")).string() + ": cannot encode the grid");
    write_file_atomically(dir / (stem + ".png"), std::string(png.begin(), png.end()));
    std::ostringstream yaml;
    yaml.precision(9);
    yaml << "image: " << stem << ".png\n"
         << "resolution: " << grid.config().cell_m << "\n"
         << "origin: [" << grid.origin().x() << ", " << grid.origin().y() << ", 0.0]\n"
         << "negate: 0\n"
         << "occupied_thresh: 0.65\n"
         << "free_thresh: 0.196\n";
    write_file_atomically(dir / (stem + ".yaml"), yaml.str());
}

const std::vector<GridLegendEntry>& grid_attribute_legend() {
    static const std::vector<GridLegendEntry> legend = {
        {GridAttributeColor::Unknown, "unknown", {128, 128, 128}},
        {GridAttributeColor::Ground, "ground", {255, 255, 255}},
        {GridAttributeColor::SeenFree, "seen free", {190, 235, 245}},
        {GridAttributeColor::Driven, "driven over", {200, 255, 200}},
        {GridAttributeColor::NearObstacle, "near obstacle", {240, 210, 170}},
        {GridAttributeColor::Blocked, "blocked", {200, 120, 40}},
        {GridAttributeColor::LowObstacle, "low obstacle", {0, 140, 255}},
        {GridAttributeColor::HighObstacle, "high obstacle", {40, 40, 220}},
        {GridAttributeColor::Wall, "wall", {0, 0, 0}},
    };
    return legend;
}

cv::Mat grid_attribute_image(const AttributedGrid& grid, int scale) {
    scale = std::max(scale, 1);
    const auto color_of = [](GridAttributeColor a) {
        const auto& c = grid_attribute_legend()[static_cast<std::size_t>(a)].bgr;
        return cv::Vec3b(c[0], c[1], c[2]);
    };
    cv::Mat image(std::max(grid.rows(), 1) * scale, std::max(grid.cols(), 1) * scale, CV_8UC3, cv::Scalar(128, 128, 128));
    for (int r = 0; r < grid.rows(); ++r) {
        for (int c = 0; c < grid.cols(); ++c) {
            const GridCell& cell = grid.at(c, r);
            GridAttributeColor a = GridAttributeColor::Unknown;
            if (cell.is_wall) a = GridAttributeColor::Wall;
            else if (grid.has_low_obstacle(c, r)) a = GridAttributeColor::LowObstacle;
            else if (grid.has_high_obstacle(c, r)) a = GridAttributeColor::HighObstacle;
            else if (cell.is_blocked) a = GridAttributeColor::Blocked;
            else if (cell.is_near_obstacle) a = GridAttributeColor::NearObstacle;
            else if (cell.is_ground && cell.driven) a = GridAttributeColor::Driven;
            else if (cell.is_ground && cell.points == 0) a = GridAttributeColor::SeenFree;
            else if (cell.is_ground) a = GridAttributeColor::Ground;
            const int y = (grid.rows() - 1 - r) * scale, x = c * scale;
            image(cv::Rect(x, y, scale, scale)).setTo(color_of(a));
        }
    }
    return image;
}

}  // namespace nbv::drivers
