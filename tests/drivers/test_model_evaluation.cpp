// `station evaluate`'s measure of a model against its world: distances to the surface (exact up
// to the surface samples' spacing, capped at max_error_m) and completeness, on a box room whose
// distances are known in closed form.
#include <gtest/gtest.h>

#include <vector>

#include "nbv/drivers/sim/model_evaluation.hpp"
#include "test_worlds.hpp"

namespace nbv::drivers {
namespace {

// A 0.6 x 0.6 m patch of points at height z over the middle of the room (2.2 m from every wall).
std::vector<Eigen::Vector3f> layer(float z) {
    std::vector<Eigen::Vector3f> points;
    for (float x = 2.7f; x <= 3.3f; x += 0.05f) {
        for (float y = 2.2f; y <= 2.8f; y += 0.05f) points.emplace_back(x, y, z);
    }
    return points;
}

const Pose2 kStart{3.0, 2.5, 0.0};

TEST(ModelEvaluation, DistancesToTheSurfaceAreMeasuredAndCapped) {
    const WorldMesh room = testing::box_room(6.0f, 5.0f, 2.6f);
    const EvaluationParams params;  // 2 cm samples: a distance is overstated by at most 1.4 cm
    // On the surface, near it, beyond the outlier distance (searched cell by cell outwards), and
    // beyond the cap (1.3 m from every wall, floor and ceiling).
    for (const auto& [z, expected] : {std::pair{0.0f, 0.0}, {0.03f, 0.03}, {0.25f, 0.25}, {1.3f, 0.5}}) {
        SCOPED_TRACE("points " + std::to_string(z) + " m above the floor");
        const ModelEvaluation e = evaluate_model(room, layer(z), kStart, params);
        EXPECT_NEAR(e.median_error_m, expected, 0.0142);
        EXPECT_GE(e.median_error_m, expected - 1e-6) << "a distance to samples never understates";
        EXPECT_EQ(e.share_beyond_outlier, expected > params.outlier_distance_m ? 1.0 : 0.0);
    }
}

// Points on a 2 cm lattice over the room's faces: the floor alone, or every face.
std::vector<Eigen::Vector3f> faces(bool all) {
    std::vector<Eigen::Vector3f> points;
    const float h = 0.02f;
    for (float u = 0.01f; u < 6.0f; u += h) {
        for (float v = 0.01f; v < 5.0f; v += h) {
            points.emplace_back(u, v, 0.0f);
            if (all) points.emplace_back(u, v, 2.6f);
        }
    }
    if (!all) return points;
    for (float z = 0.01f; z < 2.6f; z += h) {
        for (float u = 0.01f; u < 6.0f; u += h) points.emplace_back(u, 0.0f, z), points.emplace_back(u, 5.0f, z);
        for (float v = 0.01f; v < 5.0f; v += h) points.emplace_back(0.0f, v, z), points.emplace_back(6.0f, v, z);
    }
    return points;
}

TEST(ModelEvaluation, CompletenessIsTheShareOfTheVisibleSurfaceNearTheModel) {
    const WorldMesh room = testing::box_room(6.0f, 5.0f, 2.6f);
    EXPECT_GT(evaluate_model(room, faces(true), kStart).completeness, 0.99);
    // The floor is 30 of the room's 117 m^2 (its samples, on cube boundaries, count about a
    // third of the visible surface).
    const ModelEvaluation floor = evaluate_model(room, faces(false), kStart);
    EXPECT_GT(floor.completeness, 0.2);
    EXPECT_LT(floor.completeness, 0.45);
    EXPECT_LT(floor.share_beyond_outlier, 1e-9);
    EXPECT_EQ(evaluate_model(room, {}, kStart).completeness, 0.0);
}

}  // namespace
}  // namespace nbv::drivers
