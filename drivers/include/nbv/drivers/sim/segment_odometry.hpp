#pragma once
// Odometry that drifts as the simulated base's does per motion, for a base driven in small steps
// (a velocity-commanded robot, as `station sim-robot --ros`'s): each segment, a run of steps of
// one kind and sign (a drive forward or back, a turn either way), draws its distance's scale
// error, its heading drift per metre and its turn's scale error once, at its start, as
// SimulatedBase draws them per motion. Drawn per step instead, a drive of n steps would drift
// sqrt(n) times less than one motion of the same length.
#include <cstdint>
#include <random>

#include "nbv/engine/math/pose2.hpp"
#include "nbv/engine/robot_description.hpp"

namespace nbv::drivers {

class SegmentOdometry {
public:
    SegmentOdometry(OdometryNoise noise, const Pose2& start, std::uint64_t seed);
    /// One step's true motion: a turn of `turn_rad`, then a drive of `distance_m` (negative:
    /// back). A step that drives belongs to a drive's segment (an arc's turn takes that segment's
    /// turn error), one that only turns to a turn's; both 0: the robot stood, the segment ends.
    void step(double distance_m, double turn_rad);
    const Pose2& pose() const { return pose_; }

private:
    OdometryNoise noise_;
    Pose2 pose_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
    int kind_ = 0;  ///< the segment's: 0 none, +-1 a drive, +-2 a turn
    double scale_ = 0.0, drift_per_m_ = 0.0, turn_scale_ = 0.0;
};

}  // namespace nbv::drivers
