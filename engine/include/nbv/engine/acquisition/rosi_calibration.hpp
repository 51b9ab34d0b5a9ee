#pragma once
// The RoSi mount from a scan of planes (a room corner: two walls and the floor; a plain wall
// works for fewer of the errors). A full turn sees every direction twice, once from each half
// turn with the line reversed; a mount error (RosiMount: the LMS's angle zero, the scan plane's
// tilt, the mirror off the axis) moves the two views of a wall apart, so the planes fitted to
// the points are thicker than the range noise. The calibration finds the planes (RANSAC on the
// points with the mount as it was), then the mount that makes them thinnest (Nelder-Mead over the
// four errors a plane sees, the mean squared distance to each plane's best fit), twice, finding
// the planes again with the better mount. The offset along the axis and the unit's zero
// (beta_zero_rad) move the whole image and stay as they were. Pure.
#include <cstdint>
#include <vector>

#include "nbv/engine/acquisition/rosi_assembly.hpp"

namespace nbv {

struct RosiCalibrationParams {
    int max_planes = 4;              ///< the largest planes used (a corner has three)
    double plane_inlier_m = 0.03;    ///< a point within this of a plane is the plane's
    double min_plane_share = 0.05;   ///< a plane holds at least this share of the points
    int ransac_tries = 300;          ///< random planes tried per plane found
    int max_points = 20000;          ///< the points used, evenly subsampled
    int rounds = 2;                  ///< find planes, fit the mount; again with the fitted mount
    double min_range_m = 0.1;        ///< values nearer or ...
    double max_range_m = 8.0;        ///< ... further are left out
    std::uint64_t seed = 1;          ///< RANSAC's draws
};

enum class RosiCalibrationOutcome {
    Calibrated,
    NotAFullTurn,  ///< the lines turn less than a full turn: the half turns do not overlap
    TooFewPlanes,  ///< fewer than two planes: the errors cannot be told apart
};
const char* to_string(RosiCalibrationOutcome outcome);

struct RosiCalibration {
    RosiCalibrationOutcome outcome = RosiCalibrationOutcome::TooFewPlanes;
    RosiMount mount;           ///< the fitted mount (the initial one unless Calibrated)
    int planes = 0;
    int points = 0;            ///< on the planes
    double rms_before_m = 0.0; ///< the points' RMS distance to their planes (the last ones found) with the initial mount
    double rms_after_m = 0.0;  ///< ... with the fitted one
    double turn_rad = 0.0;     ///< how far the lines turned
};

/// `lines` of a full turn (or more) of a scene of planes, as the driver received them.
RosiCalibration calibrate_rosi_mount(const std::vector<RosiLine>& lines, const LmsSweep& sweep,
                                     const RosiMount& initial, const RosiCalibrationParams& params = {});

}  // namespace nbv
