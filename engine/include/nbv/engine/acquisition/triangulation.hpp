#pragma once
// Triangulation through the depth image's grid (paper, section II.B): each 2x2 block of cells
// gives up to two triangles, (i,j)-(i,j+1)-(i+1,j+1) and (i,j)-(i+1,j+1)-(i+1,j). A variable range
// threshold, growing with the range like the spacing of neighbouring beams, keeps the mesh from
// bridging depth jumps between objects.
#include "nbv/engine/acquisition/point_grid.hpp"
#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv {

struct TriangulationParams {
    double max_jump_m = 0.05;          ///< allowed range difference at zero range
    double max_jump_per_m = 0.05;      ///< plus this much per metre of range
};

/// The largest range difference allowed between two neighbours, the nearer at range_m.
inline double max_range_jump_m(double range_m, const TriangulationParams& params) {
    return params.max_jump_m + params.max_jump_per_m * range_m;
}

/// Builds vertices (one per valid cell, in the grid's frame), triangles and grid normals.
/// Remission and colors are left for the caller (see pipeline.hpp).
ScanMesh triangulate(const PointGrid& grid, const TriangulationParams& params = {});

/// Area-weighted vertex normals from the incident triangles, oriented toward the scanner at the
/// origin; a vertex without triangles gets the reversed beam direction.
void compute_grid_normals(ScanMesh& mesh);

}  // namespace nbv
