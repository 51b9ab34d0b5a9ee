#pragma once
// The world options as given (world_options.hpp adds them to a command and loads the world).
#include <Eigen/Core>
#include <optional>
#include <string>

namespace nbv::station {

struct WorldArguments {
    std::string path;  ///< empty: the built-in building
    std::string up = "y";
    double scale = 1.0;
    bool add_floor = false;
    std::optional<double> ceiling_m;
    std::optional<double> floor_z_m;         ///< --floor-z: the floor's height, not found
    std::optional<Eigen::Vector2d> start_xy;  ///< set by the command: the floor is found under it
};

}  // namespace nbv::station
