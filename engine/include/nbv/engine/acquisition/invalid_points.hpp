#pragma once
// Invalid points (paper, section II.B): a point is dropped when it is out of range, when its beam
// was reflected by two objects (a "mixed pixel" between foreground and background), or when it
// lies on the robot (or right beside its silhouette in the image, where the spot may mix the
// robot with what lies behind it).
//
// Mixed returns are found from the image alone: such a point hangs in the gap of a depth jump, so
// the segments to both of its neighbours along an image axis run almost along its beam, and both
// are much longer than the steps between the neighbours and their own outer neighbours (they lie
// on the foreground and background surfaces). A surface seen at a grazing angle, such as the
// floor far away, also has long steps along the beam, but they grow evenly from point to point.
#include "nbv/engine/acquisition/depth_image.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/robot_description.hpp"

namespace nbv {

struct InvalidPointParams {
    /// Segments to the neighbours closer than this angle to the beam count as "along the beam".
    double mixed_max_angle_rad = deg_to_rad(10.0);
    /// Only gaps longer than this (m) can hold a mixed return; smaller ones are range noise.
    double mixed_min_gap_m = 0.05;
    /// Both gaps must be this many times longer than the neighbours' outer steps.
    double mixed_gap_ratio = 3.0;
    /// Across a depth jump, a range further than this (m) from both sides' linear continuation
    /// is mixed (about 4 sigma of the continuation's noise at 1 cm range noise).
    double mixed_fit_tolerance_m = 0.05;
    /// Points within this distance (m) of the robot's body boxes are the robot.
    double body_margin_m = 0.05;
};

struct InvalidPointCounts {
    int out_of_range = 0;
    int mixed_return = 0;
    int robot_body = 0;
};

/// Sets the status of every invalid cell of `image` and returns how many of each were found.
/// Cells already marked (for example NoReturn) are left as they are.
InvalidPointCounts mark_invalid_points(DepthImage& image, const RobotDescription& robot,
                                       const InvalidPointParams& params = {});

}  // namespace nbv
