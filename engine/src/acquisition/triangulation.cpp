#include "nbv/engine/acquisition/triangulation.hpp"

#include <algorithm>
#include <cmath>

namespace nbv {
namespace {

bool connectable(const PointGrid& grid, const std::vector<float>& range, int a, int b, int c,
                 const TriangulationParams& params) {
    if (!grid.valid[a] || !grid.valid[b] || !grid.valid[c]) return false;
    const float lo = std::min({range[a], range[b], range[c]});
    const float hi = std::max({range[a], range[b], range[c]});
    return hi - lo <= max_range_jump_m(lo, params);
}

}  // namespace

ScanMesh triangulate(const PointGrid& grid, const TriangulationParams& params) {
    ScanMesh mesh;
    std::vector<std::int32_t> vertex_of_cell(grid.size(), -1);
    std::vector<float> range(grid.size(), 0.0f);
    const int n_valid = grid.count_valid();
    mesh.vertices.reserve(n_valid);
    mesh.cell.reserve(n_valid);
    for (int i = 0; i < grid.size(); ++i) {
        if (!grid.valid[i]) continue;
        vertex_of_cell[i] = static_cast<std::int32_t>(mesh.vertices.size());
        mesh.vertices.push_back(grid.xyz[i]);
        mesh.cell.push_back(i);
        range[i] = grid.xyz[i].norm();
    }
    mesh.triangles.reserve(2 * static_cast<std::size_t>(n_valid));
    auto emit = [&](int a, int b, int c) {
        std::array<std::uint32_t, 3> t = {static_cast<std::uint32_t>(vertex_of_cell[a]),
                                          static_cast<std::uint32_t>(vertex_of_cell[b]),
                                          static_cast<std::uint32_t>(vertex_of_cell[c])};
        const Eigen::Vector3f& p0 = mesh.vertices[t[0]];
        const Eigen::Vector3f n = (mesh.vertices[t[1]] - p0).cross(mesh.vertices[t[2]] - p0);
        if (n.dot(p0) > 0.0f) std::swap(t[1], t[2]);  // face the scanner
        mesh.triangles.push_back(t);
    };
    // Across the half-turn seam the last row meets the first, mirrored (see point_grid.hpp).
    const int last_row = grid.half_turn_wrap ? grid.rows : grid.rows - 1;
    for (int r = 0; r < last_row; ++r) {
        for (int c = 0; c + 1 < grid.cols; ++c) {
            const int i00 = grid.index(r, c), i01 = grid.index(r, c + 1);
            const int i10 = grid.row_offset(r, c, 1), i11 = grid.row_offset(r, c + 1, 1);
            if (connectable(grid, range, i00, i01, i11, params)) emit(i00, i01, i11);
            if (connectable(grid, range, i00, i11, i10, params)) emit(i00, i11, i10);
        }
    }
    compute_grid_normals(mesh, params.unconnected_normal);
    return mesh;
}

void compute_grid_normals(ScanMesh& mesh, UnconnectedNormal unconnected) {
    mesh.normals.assign(mesh.vertices.size(), Eigen::Vector3f::Zero());
    for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f& p0 = mesh.vertices[t[0]];
        // The cross product's length is twice the area: the sum is area weighted.
        const Eigen::Vector3f n = (mesh.vertices[t[1]] - p0).cross(mesh.vertices[t[2]] - p0);
        for (std::uint32_t v : t) mesh.normals[v] += n;
    }
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        Eigen::Vector3f& n = mesh.normals[v];
        const float length = n.norm();
        if (length > 1e-12f) {
            n /= length;
        } else if (unconnected == UnconnectedNormal::ReversedBeam) {
            n = -mesh.vertices[v].normalized();
        } else {
            continue;  // unknown: stays zero
        }
        if (n.dot(mesh.vertices[v]) > 0.0f) n = -n;
    }
}

}  // namespace nbv
