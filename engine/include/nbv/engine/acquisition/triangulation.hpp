#pragma once
// Triangulation through the depth image's grid (paper, section II.B): each 2x2 block of cells
// gives up to two triangles, (i,j)-(i,j+1)-(i+1,j+1) and (i,j)-(i+1,j+1)-(i+1,j). A variable range
// threshold, growing with the range like the spacing of neighbouring beams, keeps the mesh from
// bridging depth jumps between objects.
#include "nbv/engine/acquisition/point_grid.hpp"
#include "nbv/engine/acquisition/scan_mesh.hpp"

namespace nbv {

/// The normal of a vertex in no triangle: a lone point, or one on a surface seen so grazing
/// that its neighbours are not connected (a floor 4-8 m out).
enum class UnconnectedNormal {
    ReversedBeam,  ///< towards the scanner along the beam: a guess, 70-80 deg off such a floor
    Unknown,       ///< zero: left out of the registration's surfels (voxel_downsample)
};

struct TriangulationParams {
    double max_jump_m = 0.05;          ///< allowed range difference at zero range
    double max_jump_per_m = 0.05;      ///< plus this much per metre of range
    /// Measured: with the reversed beam, Freiburg 52's far floor, ceiling and walls tilted 30-40
    /// deg towards the scanner in the model's surfels, and their point-to-plane pull slid the
    /// next corridor image back toward the earlier ones (the mission sets Unknown). On single
    /// pairs the guess keeps far grazing surfaces in the registration: the ablation's striped
    /// corridor holds 12 of 12 pairs with it, 11 with Unknown (one converges 1.7 m off, its far
    /// barcode left out), so it stays the default here.
    UnconnectedNormal unconnected_normal = UnconnectedNormal::ReversedBeam;
};

/// The largest range difference allowed between two neighbours, the nearer at range_m.
inline double max_range_jump_m(double range_m, const TriangulationParams& params) {
    return params.max_jump_m + params.max_jump_per_m * range_m;
}

/// Builds vertices (one per valid cell, in the grid's frame), triangles and grid normals.
/// Remission and colors are left for the caller (see pipeline.hpp).
ScanMesh triangulate(const PointGrid& grid, const TriangulationParams& params = {});

/// Area-weighted vertex normals from the incident triangles, oriented toward the scanner at the
/// origin; a vertex without triangles gets `unconnected`'s.
void compute_grid_normals(ScanMesh& mesh, UnconnectedNormal unconnected = UnconnectedNormal::ReversedBeam);

}  // namespace nbv
