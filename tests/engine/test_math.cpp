#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "nbv/engine/math/nelder_mead.hpp"
#include "nbv/engine/math/pose2.hpp"
#include "nbv/engine/math/random.hpp"

namespace nbv {
namespace {

TEST(Rng, SameSeedSameSequenceOtherSeedOtherSequence) {
    Rng a(42), b(42), c(43);
    for (int i = 0; i < 100; ++i) {
        const auto x = a.next_u64();
        EXPECT_EQ(x, b.next_u64());
        EXPECT_NE(x, c.next_u64());
    }
}

TEST(Rng, StreamsAreIndependent) {
    Rng a(7, 1), b(7, 2);
    int equal = 0;
    for (int i = 0; i < 100; ++i) equal += a.next_u64() == b.next_u64();
    EXPECT_EQ(equal, 0);
}

TEST(Rng, NormalHasUnitMomentsAndUniformStaysInRange) {
    Rng rng(3);
    double sum = 0, sum_sq = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double x = rng.normal();
        sum += x, sum_sq += x * x;
        const double u = rng.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
    }
    EXPECT_NEAR(sum / n, 0.0, 0.01);
    EXPECT_NEAR(sum_sq / n, 1.0, 0.01);
}

TEST(Pose2, InverseAndCompositionIdentities) {
    Rng rng(5);
    for (int i = 0; i < 200; ++i) {
        const Pose2 a{rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-3.1, 3.1)};
        const Pose2 b{rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-3.1, 3.1)};
        const Pose2 identity = a * a.inverse();
        EXPECT_NEAR(identity.x_m, 0.0, 1e-9);
        EXPECT_NEAR(identity.y_m, 0.0, 1e-9);
        EXPECT_NEAR(identity.yaw_rad, 0.0, 1e-9);
        // Composition matches the 3D transforms.
        const Eigen::Isometry3d ab = a.to_isometry() * b.to_isometry();
        const Pose2 c = a * b;
        EXPECT_TRUE(ab.isApprox(c.to_isometry(), 1e-9)) << a << " * " << b;
    }
}

TEST(Angles, WrapAngleStaysInHalfOpenInterval) {
    EXPECT_NEAR(wrap_angle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
    EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);
    EXPECT_NEAR(wrap_angle(deg_to_rad(370)), deg_to_rad(10), 1e-12);
    EXPECT_NEAR(wrap_angle(1e-9), 1e-9, 1e-15);
}

TEST(NelderMead, FindsTheMinimumOfAShiftedQuadratic) {
    const Eigen::Vector3d target(1.0, -2.0, 0.5);
    auto f = [&](const Eigen::VectorXd& x) { return (x - target).squaredNorm() + 3.0; };
    const auto r = nelder_mead(f, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Constant(3, 0.5),
                               {2000, 1e-14});
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR((r.x - target).norm(), 0.0, 1e-5);
    EXPECT_NEAR(r.value, 3.0, 1e-9);
}

TEST(NelderMead, RosenbrockValley) {
    auto f = [](const Eigen::VectorXd& x) {
        return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
    };
    Eigen::VectorXd x0(2);
    x0 << -1.2, 1.0;
    const auto r = nelder_mead(f, x0, Eigen::VectorXd::Constant(2, 0.1), {5000, 1e-16});
    EXPECT_NEAR(r.x[0], 1.0, 1e-3);
    EXPECT_NEAR(r.x[1], 1.0, 2e-3);
}

}  // namespace
}  // namespace nbv
