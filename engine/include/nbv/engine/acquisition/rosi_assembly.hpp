#pragma once
// A real RoSi image from the lines of a turning LMS200 (paper, section II.A): each line comes with
// each value's rotation-unit angle at the time it was measured (the driver maps the
// line's time to the unit's clock and interpolates the unit's angle), and the scanner's mount on
// the unit (RosiMount, from a calibration) turns each value into a point. The image keeps the
// engine's grid (RosiGeometry: rows by beta, columns by alpha) so that every later step works on
// it as on a simulated one: each row takes the line turned closest to the row's beta, and each
// cell keeps the angles that give its point exactly (DepthImage::point), near the cell's nominal
// ones. Pure: no port, no clock.
#include <Eigen/Core>
#include <vector>

#include "nbv/engine/acquisition/depth_image.hpp"
#include "nbv/engine/acquisition/rosi_geometry.hpp"

namespace nbv {

/// How the LMS200 sits on the rotation unit, in the unit's turning frame: at axis angle beta the
/// frame is the scanner frame turned by beta about its z axis (the rotation axis, forward); the
/// scan plane is nominally its x-z plane with the beam at LMS angle a along
/// (cos a, 0, sin a) (a = 90 deg: along the axis). Each error moves the points of the two half
/// turns apart, which is what the calibration measures (rosi_calibration.hpp).
struct RosiMount {
    double alpha_zero_rad = 0.0;  ///< the LMS's angle 0 turned this far about the frame's y (in the plane)
    double tilt_rad = 0.0;        ///< the scan plane turned about the frame's x: it misses the axis
    double offset_x_m = 0.0;      ///< the mirror's centre off the axis, in the scan plane
    double offset_y_m = 0.0;      ///< ... and across it
    double offset_z_m = 0.0;      ///< ... and along the axis (no calibration sees it: a shift of the image)
    double beta_zero_rad = 0.0;   ///< the unit's angle at which the scan plane is the scanner's x-z plane
};

/// The scanner-frame point of one value: LMS angle `lms_angle_rad`, the unit at `axis_rad`.
Eigen::Vector3d mounted_point(const RosiMount& mount, double lms_angle_rad, double axis_rad, double range_m);

/// One LMS line as the driver received it.
struct RosiLine {
    std::vector<float> range_m;    ///< value j at LMS angle first_angle + j * step; NaN: no echo
    std::vector<float> remission;  ///< in [0, 1] where the unit gives it; empty: none (0)
    /// The unit's (unwrapped) angle when each value was measured (the driver's timing: a line's
    /// values are measured in one or more passes of the LMS's mirror while the unit turns).
    std::vector<double> axis_rad;
    /// The unit's angle at the line's middle value (what the line's row is chosen by).
    double mid_axis_rad() const { return axis_rad.empty() ? 0.0 : axis_rad[axis_rad.size() / 2]; }
};

/// The LMS's line: its values' angles. The 180 deg variant measures at 0 .. 180 deg, the 100 deg
/// one at 40 .. 140 deg; one value more than the geometry has columns (values sit on the bins'
/// edges, the geometry's columns at their centres).
struct LmsSweep {
    double first_angle_rad = 0.0;
    double step_rad = 0.0;
    int values = 0;
    /// The sweep that fills `geometry`'s columns (cone and alpha step).
    static LmsSweep for_geometry(const RosiGeometry& geometry);
};

struct RosiAssemblyReport {
    int lines_used = 0;      ///< rows filled
    int rows_missing = 0;    ///< rows no line came near (the unit turned too fast for the line rate)
    double max_row_offset_rad = 0.0;  ///< the largest angle between a row's beta and its line's
};

/// The image of a half turn from `lines` (any order, any number of turns: each row takes the line
/// nearest its beta modulo a half turn, within a row step). Values beyond the range limits keep
/// their range and are Valid (mark_invalid_points judges them); NaN ones are NoReturn.
/// Throws std::invalid_argument for lines whose value count is not the sweep's (or whose angles
/// or remissions are not one per value).
DepthImage assemble_rosi_image(const std::vector<RosiLine>& lines, const RosiGeometry& geometry,
                               const RosiMount& mount, RosiAssemblyReport* report = nullptr);

}  // namespace nbv
