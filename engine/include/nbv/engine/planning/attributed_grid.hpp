#pragma once
// The paper's attributed 2D grid (section III.A): the registered points projected into square
// cells on the floor plane. Direct attributes come from the points of each cell: isExplored (any
// point fell into it), the minimum and maximum height, hasLowObstacle (points the platform would
// hit) and hasHighObstacle (points above the platform and below the ceiling, such as a door's
// lintel or a shelf's top). The ceiling is not a fixed height: it is the highest surface seen
// around each cell, so that a 2.3 m ceiling is no lintel and a shelf at 2.6 m under a 3.5 m
// ceiling is an obstacle.
// Indirect attributes follow from those: isWall (both obstacles), isGround (explored, no low
// obstacle) and isNearObstacle (ground within the robot's radius plus a margin of a low
// obstacle: no place for a view). Paths need only the radius itself free (is_blocked), so that
// the robot passes doors narrower than its diameter plus two margins.
//
// Heights are measured from the floor (GridConfig::floor_z_m in the map frame, Z up).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace nbv {

inline constexpr float kNoHeight = std::numeric_limits<float>::infinity();

struct GridConfig {
    double cell_m = 0.05;
    double floor_z_m = 0.0;               ///< the floor's height in the map frame
    /// Points between these heights above the floor would hit the platform (low obstacles);
    /// below the lower one they are floor.
    double low_obstacle_min_m = 0.06;
    double platform_height_m = 1.05;      ///< the robot's height, scanner included
    /// Points above the platform are high obstacles unless they belong to the ceiling: within
    /// ceiling_band_m of the highest point seen within ceiling_reach_m of the cell (a square of
    /// that half-width; cells with fewer than min_points points do not count). The band holds
    /// the sensor's noise and a registration's tilt (0.5 deg at 8 m lifts a point 7 cm); the
    /// reach lets a lintel's underside inside a thick wall see the ceiling on both sides. The
    /// random-building suite's ceilings of 2.3-2.4 m made 64 of 89 doors found false with a
    /// fixed ceiling at 2.4 m (docs/PERFORMANCE.md).
    double ceiling_band_m = 0.15;
    double ceiling_reach_m = 0.5;
    /// Points a cell needs for an obstacle (noise): 2 let a stray pair (mixed returns behind a
    /// jamb's edge) block a doorway's middle in Freiburg 52. At most GridCell::kLowestHigh.
    int min_points = 3;
    double robot_radius_m = 0.275;        ///< the footprint's radius (the default robot's)
    double near_obstacle_margin_m = 0.10; ///< kept free beyond the radius
    /// Where the robot stood, low-obstacle points count as its own body or noise only this far
    /// inside its footprint: the pose it stood at is an estimate, and a door jamb that the true
    /// footprint passed by a few centimetres need not be erased by the estimated one. Off (0) by
    /// default: measured in docs/PERFORMANCE.md (Freiburg 52 seed 4: 75.7 -> 92.9% at 0.10 m,
    /// but the built-in building then takes 31 images; no consistent gain at 0.05 m).
    double driven_clear_margin_m = 0.0;
};

struct GridCell {
    /// How many of the lowest points above the platform a cell keeps (GridConfig::min_points).
    static constexpr int kLowestHigh = 4;
    std::uint16_t points = 0;         ///< isExplored when > 0
    std::uint16_t low_points = 0;
    std::uint16_t high_points = 0;    ///< above the platform (ceiling included)
    /// The heights of the lowest high_points, ascending (+inf where fewer): enough to tell
    /// whether min_points of them lie below the ceiling, wherever update_indirect() finds it.
    std::array<float, kLowestHigh> lowest_high_m = {kNoHeight, kNoHeight, kNoHeight, kNoHeight};
    float min_height_m = 0.0f;        ///< above the floor, of all points (valid when explored)
    float max_height_m = 0.0f;
    /// A beam passed over the cell lower than low_obstacle_min_m on its way to the floor: free
    /// floor, though no point fell into it (floor points grow sparse with the distance).
    bool seen_free = false;
    /// The robot stood here: free floor, known without a point (the scanner cannot see the floor
    /// under and right around its own body).
    bool driven = false;
    /// ... and well inside its footprint (GridConfig::driven_clear_margin_m): no low obstacle
    /// whatever points fell here (its own body, noise).
    bool driven_clear = false;
    /// The base refused to drive on because its footprint would touch something here (a
    /// sensed low obstacle the scanner's points did not show; see AttributedGrid::mark_bump).
    bool bumped = false;
    bool is_explored() const { return points > 0 || driven || seen_free; }
    // Indirect attributes (update_indirect()):
    /// hasHighObstacle: min_points points above the platform and below the ceiling band.
    bool has_high_obstacle = false;
    bool is_wall = false;
    bool is_ground = false;
    bool is_near_obstacle = false;
    /// Within the robot's radius of a low obstacle (no margin): the centre cannot pass here.
    /// Paths avoid these; views avoid the wider isNearObstacle.
    bool is_blocked = false;
};

class AttributedGrid {
public:
    explicit AttributedGrid(GridConfig config = {});

    const GridConfig& config() const { return config_; }
    int cols() const { return cols_; }
    int rows() const { return rows_; }
    /// The map position of cell (0, 0)'s lower corner.
    const Eigen::Vector2d& origin() const { return origin_; }

    /// Projects points (map frame) into the grid, growing it where needed. Indirect attributes
    /// are stale until update_indirect().
    void add_points(const std::vector<Eigen::Vector3f>& points_map);
    void add_points(const std::vector<Eigen::Vector3f>& points_scan, const Eigen::Isometry3d& T_map_scan);
    /// Adds one image's points (scanner frame) and the free floor its floor beams passed over: the
    /// last part of each beam to a floor point, where it ran lower than low_obstacle_min_m.
    void add_image(const std::vector<Eigen::Vector3f>& points_scan, const Eigen::Isometry3d& T_map_scan);
    /// Marks the disc the robot's footprint covers at `xy` (map frame) as driven-over free floor.
    void mark_driven(const Eigen::Vector2d& xy, double radius_m);
    /// A low obstacle the base sensed at `xy` (map frame): the cell holding it counts as one
    /// whatever the points and the driven footprints say.
    void mark_bump(const Eigen::Vector2d& xy);
    /// Marks what the footprint swept driving straight from a to b.
    void mark_driven_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius_m);
    void clear();
    /// Recomputes hasHighObstacle (with the ceiling seen so far), isWall, isGround and
    /// isNearObstacle from the direct attributes.
    void update_indirect();

    bool contains(int col, int row) const { return col >= 0 && row >= 0 && col < cols_ && row < rows_; }
    const GridCell& at(int col, int row) const { return cells_[static_cast<std::size_t>(row) * cols_ + col]; }
    bool explored(int col, int row) const { return contains(col, row) && at(col, row).is_explored(); }
    bool has_low_obstacle(int col, int row) const;
    bool has_high_obstacle(int col, int row) const;

    /// The cell holding map position (x, y), if the grid covers it.
    std::optional<Eigen::Vector2i> cell_of(const Eigen::Vector2d& xy) const;
    Eigen::Vector2d cell_center(int col, int row) const;

private:
    void grow_to_cover(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy);
    /// hasLowObstacle of one cell: bumped, or enough low points outside a driven footprint's core.
    bool low_obstacle(const GridCell& cell) const;
    /// Per cell, the highest point within ceiling_reach_m (-inf where none).
    std::vector<float> local_ceiling() const;

    GridConfig config_;
    Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
    int cols_ = 0, rows_ = 0;
    std::vector<GridCell> cells_;
};

}  // namespace nbv
