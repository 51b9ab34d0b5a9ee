#pragma once
// How good a model is, against the world it was made of (truth: for evaluation tools only).
//
// Completeness: the world's surfaces that a scanner could see from the free space are found by
// casting rays from probe positions (every probe_spacing_m on the floor where the robot fits and
// which the start connects to, at the scanner's height, rays over the whole sphere up to the
// range); their hits, thinned to one per sample_spacing_m cube, are the visible surface. The
// share of those with a model point within completeness_distance_m is the completeness.
//
// Accuracy: each model point's distance to the world's surface, measured to surface samples
// accuracy_sample_m apart in rows (which overstates a distance by at most 0.71 of that),
// counted as max_error_m when none is nearer.
#include <Eigen/Core>
#include <vector>

#include "nbv/drivers/world/world_mesh.hpp"
#include "nbv/engine/math/pose2.hpp"

namespace nbv::drivers {

struct EvaluationParams {
    double completeness_distance_m = 0.05;
    double outlier_distance_m = 0.10;     ///< accuracy: the share of points farther than this
    double probe_spacing_m = 0.5;
    double sensor_height_m = 0.85;        ///< above the floor
    double range_m = 8.0;
    double footprint_radius_m = 0.275;    ///< probes only where the robot fits (the default robot)
    double robot_height_m = 1.05;
    int rays_per_probe = 6000;
    double sample_spacing_m = 0.05;       ///< visible surface thinned to one point per cube
    double accuracy_sample_m = 0.02;
    double max_error_m = 0.5;             ///< larger distances are counted as this
};

struct ModelEvaluation {
    int probes = 0;
    std::size_t visible_samples = 0;
    std::size_t covered_samples = 0;
    double completeness = 0.0;
    std::size_t model_points = 0;
    double mean_error_m = 0.0, median_error_m = 0.0, p95_error_m = 0.0;
    double share_beyond_outlier = 0.0;  ///< model points farther than outlier_distance_m
    /// With the model's points given image by image (image_points): the visible samples covered
    /// by the first k + 1 images, for each k (how completeness grew over the mission).
    std::vector<std::size_t> covered_by_image;
};

/// Compares `model_points` (world frame) with `world`; `start` is where the robot started (the
/// free space it can reach begins there). `image_points`, where given, says how many of the
/// model's points each image gave, in the order they lie in model_points (their sum is its
/// size). Throws std::invalid_argument for a start in a wall or counts that do not add up.
ModelEvaluation evaluate_model(const WorldMesh& world, const std::vector<Eigen::Vector3f>& model_points,
                               const Pose2& start, const EvaluationParams& params = {},
                               const std::vector<std::size_t>& image_points = {});

}  // namespace nbv::drivers
