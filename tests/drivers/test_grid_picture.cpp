// The attributed grid as a picture (drivers/io/grid_files.hpp): each colour means what its legend
// says. Floor with points of its own is ground, floor a beam passed low over on its way to the
// floor beyond (as through a door) is "seen free", the robot's footprint is "driven over".
#include <gtest/gtest.h>

#include "nbv/drivers/io/grid_files.hpp"

namespace nbv {
namespace {

TEST(GridPicture, EachColourIsWhatItsLegendSays) {
    // A scanner 0.85 m above the floor sees floor points 4 m and 6 m ahead; the robot stood at the origin.
    Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
    T_map_scan.translation() = Eigen::Vector3d(0.0, 0.0, 0.85);
    AttributedGrid grid;
    grid.add_image({{4.0f, 0.0f, -0.85f}, {6.0f, 0.0f, -0.85f}}, T_map_scan);
    grid.mark_driven({0.0, 0.0}, 0.3);
    grid.update_indirect();
    const cv::Mat picture = drivers::grid_attribute_image(grid, 1);
    const auto colour_at = [&](double x) {
        const Eigen::Vector2i c = *grid.cell_of({x, 0.0});
        return picture.at<cv::Vec3b>(grid.rows() - 1 - c.y(), c.x());
    };
    const auto legend = [](const char* name) {
        for (const auto& e : drivers::grid_attribute_legend()) {
            if (std::string(e.name) == name) return cv::Vec3b(e.bgr[0], e.bgr[1], e.bgr[2]);
        }
        ADD_FAILURE() << "no legend entry " << name;
        return cv::Vec3b();
    };
    EXPECT_EQ(colour_at(0.0), legend("driven over"));
    EXPECT_EQ(colour_at(3.8), legend("seen free"));  // passed over, never stood on
    EXPECT_EQ(colour_at(4.0), legend("ground"));     // its own floor point
    EXPECT_EQ(colour_at(2.0), legend("unknown"));
    // The legend's colours are distinct: none stands for two things.
    const auto& entries = drivers::grid_attribute_legend();
    for (std::size_t i = 0; i < entries.size(); ++i) {
        EXPECT_EQ(static_cast<std::size_t>(entries[i].attribute), i);
        for (std::size_t j = i + 1; j < entries.size(); ++j) EXPECT_NE(entries[i].bgr, entries[j].bgr) << entries[i].name;
    }
}

}  // namespace
}  // namespace nbv
