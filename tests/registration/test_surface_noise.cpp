// The noise measured in the data (surface_noise_m) and the acceptance judged against it.
#include <gtest/gtest.h>

#include "nbv/engine/math/random.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/point_normals.hpp"

namespace nbv {
namespace {

struct NoisyRoom {
    std::vector<Eigen::Vector3f> points;
    std::vector<Eigen::Vector3f> normals;
};

// The six faces of a 6 x 4 x 2.5 m box sampled every 4 cm, each point moved along its face's
// normal by Gaussian noise of sigma_m (the noise a range sensor leaves on planes).
NoisyRoom noisy_room(double sigma_m, std::uint64_t seed) {
    const Eigen::Vector3d size(6.0, 4.0, 2.5);
    constexpr double kStep = 0.04;
    Rng rng(seed);
    NoisyRoom room;
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (double side : {0.0, 1.0}) {
            for (double a = kStep / 2; a < size[u]; a += kStep) {
                for (double b = kStep / 2; b < size[v]; b += kStep) {
                    Eigen::Vector3d p;
                    p[axis] = side * size[axis] + rng.normal(0.0, sigma_m), p[u] = a, p[v] = b;
                    Eigen::Vector3d n = Eigen::Vector3d::Zero();
                    n[axis] = side > 0 ? -1.0 : 1.0;  // facing the room's inside
                    room.points.push_back((p - size / 2).cast<float>());
                    room.normals.push_back(n.cast<float>());
                }
            }
        }
    }
    return room;
}

SurfelCloud surfels(const NoisyRoom& room) {
    return surfels_from_points(room.points, room.normals, {}, {}, Eigen::Vector3f::Zero());
}

TEST(SurfaceNoise, MeasuresTheNoiseOfPlanesFromTheDataAlone) {
    for (double sigma : {0.002, 0.008, 0.02}) {
        SCOPED_TRACE(sigma);
        const NoisyRoom room = noisy_room(sigma, 7);
        EXPECT_NEAR(surface_noise_m(room.points), sigma, 0.1 * sigma);
        EXPECT_NEAR(surfels(room).noise_m, sigma, 0.1 * sigma);
    }
    // Too few points for any neighbourhood: unknown.
    EXPECT_EQ(surface_noise_m({Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX()}), 0.0);
}

TEST(SurfaceNoise, AMergedCloudCarriesTheWeightedNoiseAndDownsamplingKeepsIt) {
    SurfelCloud a = surfels(noisy_room(0.002, 1));
    const SurfelCloud b = surfels(noisy_room(0.008, 2));
    const double expected = std::sqrt((a.noise_m * a.noise_m + b.noise_m * b.noise_m) / 2.0);
    a.append(b, Eigen::Isometry3d::Identity());
    EXPECT_NEAR(a.noise_m, expected, 1e-9);
    EXPECT_EQ(voxel_downsample(a, 0.1).noise_m, a.noise_m);
}

TEST(IcpAcceptance, TheResidualIsJudgedAgainstTheNoiseMeasuredInTheClouds) {
    // Two draws of a room with 8 mm noise, registered from the truth: the pairs' RMS is a few
    // millimetres, well within twice the clouds' noise. Told the clouds hold 1 mm, the same
    // result is refused as a residual too large.
    const SurfelCloud target = surfels(noisy_room(0.008, 11));
    SurfelCloud source = surfels(noisy_room(0.008, 12));
    IcpParams params;
    params.lambda_remission_m2 = 0, params.remission_residual_weight = 0;
    params.max_rms_noise_ratio = 2.0;
    const IcpResult measured = register_icp(target, source, Eigen::Isometry3d::Identity(), params);
    EXPECT_TRUE(measured.accepted()) << measured.failure;
    EXPECT_NEAR(measured.noise_m, std::hypot(target.noise_m, source.noise_m), 1e-9);
    EXPECT_NEAR(measured.noise_m, 0.008 * std::sqrt(2.0), 0.0015);
    EXPECT_LT(measured.T_target_source.translation().norm(), 0.005);

    SurfelCloud quiet_target = target;
    quiet_target.noise_m = source.noise_m = 0.001;
    const IcpResult claimed = register_icp(quiet_target, source, Eigen::Isometry3d::Identity(), params);
    EXPECT_EQ(claimed.rejection, Rejection::ResidualTooLarge);
    EXPECT_NE(claimed.failure.find("residual too large"), std::string::npos) << claimed.failure;
    EXPECT_NEAR(claimed.rms_m, measured.rms_m, 1e-9);
}

}  // namespace
}  // namespace nbv
