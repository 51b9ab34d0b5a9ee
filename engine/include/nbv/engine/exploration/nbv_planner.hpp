#pragma once
// The paper's exploration strategy (section III.C): MakeFirstScan, then FastRoomScan (n images
// 360/n apart at one position, the loop closed by the mission, room or floor decided by the
// share of unreflected beams), ExploreRoom or ExploreFloor (the next best view on the attributed
// grid with that kind's weights, restricted to the space the robot is in), FindNewRoom (doors
// from the grid, the nearest unused one approached and crossed, then FastRoomScan again) and
// Finished (no unused door and no view worth taking anywhere the robot can reach).
#include <optional>

#include "nbv/engine/exploration/exploration_planner.hpp"
#include "nbv/engine/planning/grid_path.hpp"
#include "nbv/engine/planning/view_rating.hpp"

namespace nbv {

struct NbvParams {
    int ring_images = 3;                 ///< FastRoomScan's n (a 180 deg cone overlaps 60 deg)
    /// A space whose ring leaves at least this share of beams unreflected is a floor (corridor).
    double floor_unreflected_share = 0.0025;
    RatingParams room_rating = make_rating(0.3, 1.0);   ///< ExploreRoom's w_h, w_u
    RatingParams floor_rating = make_rating(0.15, 1.0); ///< ExploreFloor's: reach farther along
    /// A view is worth taking while its gain (the unknown part of G) is at least this share of the
    /// window's beams: a space is done when its best view falls below it.
    double min_gain_share = 0.1;
    /// The share of the window's beams that must end on known walls: overlap for registration.
    double min_overlap_share = 0.3;
    /// A stop's quality = (the gain of its first image + that of a second one facing the other
    /// way, where that half also gains at least min_gain_share and sees min_overlap_share on
    /// known walls) times the registrable share, times exp(-path cost / path_decay_m). The known
    /// walls are the overlap constraint, not coverage: G (their w_h share) is left out.
    double path_decay_m = 6.0;
    double min_view_separation_m = 0.6;  ///< views keep this far from earlier image positions
    /// Views keep the robot's radius plus this from low obstacles and unexplored space (room to
    /// turn and leave): 0.6 m for the 0.8 m robot, as when it was a fixed 0.6 m, which left a
    /// 0.55 m robot no view in a corridor under 1.2 m wide.
    double view_clearance_margin_m = 0.2;
    int max_views_per_space = 10;        ///< a space is done after this many images beyond its ring, in any case
    DoorParams doors{};
    double door_approach_m = 0.9;        ///< the crossing starts this far before the door
    double door_exit_m = 1.1;            ///< and ends this far behind it (less where unexplored)
    double door_keepout_m = 0.15;        ///< beyond half the door width: no passing while exploring a space
    int max_failures = 2;                ///< a goal is blacklisted after this many failed tries
    double blacklist_radius_m = 0.5;
    PathParams path{};

    static RatingParams make_rating(double weight_wall, double weight_unknown);
};

class NbvPlanner final : public ExplorationPlanner {
public:
    explicit NbvPlanner(NbvParams params = {});

    std::string name() const override { return "nbv"; }
    Proposal propose(const AttributedGrid& grid, const Pose2& robot) override;
    void report(const Proposal& proposal, const Outcome& outcome) override;
    PlannerCheckpoint checkpoint() const override;
    void restore(const PlannerCheckpoint& checkpoint) override;

    const NbvParams& params() const { return params_; }

    /// The best view from `robot` (nullopt when none is worth taking; `why` says why), rated
    /// with `rating`, among the cells `planner` may reach; one image, or two facing opposite
    /// ways where both gain.
    std::optional<Proposal> best_view(const AttributedGrid& grid, const PathPlanner& planner,
                                      const Pose2& robot, const RatingParams& rating,
                                      std::string& why, const std::vector<std::uint8_t>& opaque = {}) const;

private:
    Proposal ring_here(const Pose2& robot, int first, int images, std::string reason) const;
    std::optional<Proposal> door_crossing(const AttributedGrid& grid, const Pose2& robot, std::string& why);
    /// The cells around the doors (only the refused ones with `refused_only`), as a path
    /// planner's forbidden mask.
    std::vector<std::uint8_t> door_keepout(const AttributedGrid& grid, bool refused_only = false) const;
    /// The openings of the doors not crossed yet, as rate_views' opaque mask.
    std::vector<std::uint8_t> door_openings(const AttributedGrid& grid) const;

    NbvParams params_;
    std::vector<int> door_failures_;
    std::vector<Eigen::Vector2d> view_positions_;            ///< where images were taken
    int first_ring_images_ = 0;  ///< images the ring already has (MakeFirstScan's one)
    int current_space_ = -1;
    std::vector<int> ring_images_;         ///< the ring being taken
    std::vector<double> ring_unreflected_;
};

}  // namespace nbv
