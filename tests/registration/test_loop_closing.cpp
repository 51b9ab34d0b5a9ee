#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/math/random.hpp"
#include "nbv/engine/registration/loop_closing.hpp"
#include "nbv/engine/registration/pose_graph.hpp"
#include "nbv/engine/registration/scan_map.hpp"

namespace nbv {
namespace {

Eigen::Isometry3d random_pose(Rng& rng, double t_max, double r_max) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
    T.linear() = Eigen::AngleAxisd(rng.uniform(-r_max, r_max), axis.normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(rng.uniform(-t_max, t_max), rng.uniform(-t_max, t_max),
                                      rng.uniform(-t_max, t_max));
    return T;
}

double angle_deg(const Eigen::Matrix3d& R) { return rad_to_deg(Eigen::AngleAxisd(R).angle()); }

TEST(Slerp, EndsMidpointAndSmallAngles) {
    Rng rng(1);
    for (double angle : {1e-9, 1e-4, 0.5, 3.0}) {
        const Eigen::Vector3d axis = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
        const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
        EXPECT_TRUE(slerp_from_identity(q, 0.0).isApprox(Eigen::Quaterniond::Identity()));
        EXPECT_LT(q.angularDistance(slerp_from_identity(q, 1.0)), 1e-9);
        const Eigen::AngleAxisd half(slerp_from_identity(q, 0.5));
        EXPECT_NEAR(half.angle(), angle / 2, 1e-9);
        // Constant angular speed: s = 0.25 twice is s = 0.5.
        const Eigen::Quaterniond quarter = slerp_from_identity(q, 0.25);
        EXPECT_LT((quarter * quarter).angularDistance(slerp_from_identity(q, 0.5)), 1e-9);
    }
}

TEST(LoopClosing, AClosedLoopIsLeftAlone) {
    Rng rng(2);
    std::vector<Eigen::Isometry3d> poses;
    for (int k = 0; k < 6; ++k) poses.push_back(random_pose(rng, 5, 3));
    const Eigen::Isometry3d measured = poses.front().inverse() * poses.back();
    const auto corrected = distribute_loop_error(poses, measured);
    for (int k = 0; k < 6; ++k) EXPECT_TRUE(corrected[k].isApprox(poses[k], 1e-9));
}

TEST(LoopClosing, ProductOfTheLoopBecomesTheIdentityAndTheErrorIsSpread) {
    Rng rng(3);
    for (int trial = 0; trial < 50; ++trial) {
        const int n = 3 + trial % 8;
        // A ring at one place (as in FastRoomScan) with a drifting chain.
        std::vector<Eigen::Isometry3d> truth, chained;
        Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
        for (int k = 0; k < n; ++k) {
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.linear() = Eigen::AngleAxisd(2 * M_PI * k / n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            T.translation() = Eigen::Vector3d(2, 3, 0.85);
            truth.push_back(T);
            if (k > 0) drift = drift * random_pose(rng, 0.01, deg_to_rad(0.3));
            chained.push_back(T * drift);
        }
        const Eigen::Isometry3d measured = truth.front().inverse() * truth.back();
        EXPECT_GT(loop_error(chained, measured).translation().norm() + 1e-12, 0.0);
        const auto corrected = distribute_loop_error(chained, measured);
        const Eigen::Isometry3d residual = loop_error(corrected, measured);
        EXPECT_LT(residual.translation().norm(), 1e-9);
        EXPECT_LT(angle_deg(residual.linear()), 1e-7);
        EXPECT_TRUE(corrected.front().isApprox(chained.front(), 1e-12));
        // Each image's correction is its share k/n of the last one's.
        const Eigen::Vector3d last_shift = corrected.back().translation() - chained.back().translation();
        for (int k = 0; k < n; ++k) {
            const Eigen::Vector3d shift = corrected[k].translation() - chained[k].translation();
            EXPECT_LT((shift - last_shift * k / (n - 1)).norm(), 1e-9);
        }
    }
}

TEST(LoopClosing, NeedsTwoPoses) {
    EXPECT_THROW(distribute_loop_error({Eigen::Isometry3d::Identity()}, Eigen::Isometry3d::Identity()),
                 std::invalid_argument);
}

}  // namespace
}  // namespace nbv

namespace nbv {
namespace {

TEST(PoseGraph, ExactConstraintsGiveBackThePoses) {
    Rng rng(4);
    std::vector<Eigen::Isometry3d> truth;
    for (int k = 0; k < 8; ++k) truth.push_back(random_pose(rng, 3, 1));
    std::vector<PoseConstraint> constraints;
    for (int k = 1; k < 8; ++k) {
        PoseConstraint c;
        c.a = k - 1, c.b = k, c.T_a_b = truth[k - 1].inverse() * truth[k];
        c.information = isotropic_information(0.01, 0.01);
        constraints.push_back(c);
    }
    std::vector<Eigen::Isometry3d> start = truth;
    for (int k = 1; k < 8; ++k) start[k] = random_pose(rng, 0.05, 0.05) * truth[k];
    const PoseGraphResult r = optimise_pose_graph(start, constraints);
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_TRUE(r.T_map_scan[0].isApprox(truth[0], 1e-12));  // held fixed
    for (int k = 1; k < 8; ++k) EXPECT_TRUE(r.T_map_scan[k].isApprox(truth[k], 1e-6)) << k;
    for (const auto& c : constraints) {
        EXPECT_LT(constraint_error(c, r.T_map_scan[c.a], r.T_map_scan[c.b]).norm(), 1e-6);
    }
}

// A chain of ten images held by odometry (2 cm, 1 deg) and pairwise registrations (1 cm,
// 0.2 deg) to the two images before each; one registration 20 cm and 2 deg off is outvoted:
// left out, and every pose within a centimetre of the truth. Without the outlier test it bends
// the chain.
TEST(PoseGraph, AWrongRegistrationIsLeftOutAndThePosesKept) {
    Rng rng(9);
    std::vector<Eigen::Isometry3d> truth;
    for (int k = 0; k < 10; ++k) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = Eigen::Vector3d(1.5 * k, 0.3 * std::sin(k), 0.0);
        T.linear() = Eigen::AngleAxisd(0.2 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        truth.push_back(T);
    }
    std::vector<PoseConstraint> c;
    const auto measure = [&](int a, int b, PoseConstraint::Source source, double sigma_m, double sigma_rad) {
        PoseConstraint e;
        e.a = a, e.b = b, e.source = source;
        e.T_a_b = random_pose(rng, 0.3 * sigma_m, 0.3 * sigma_rad) * (truth[a].inverse() * truth[b]);
        e.information = isotropic_information(sigma_m, sigma_rad);
        c.push_back(e);
    };
    for (int k = 1; k < 10; ++k) {
        measure(k - 1, k, PoseConstraint::Source::Odometry, 0.02, deg_to_rad(1.0));
        for (int j = std::max(0, k - 2); j < k; ++j) {
            measure(j, k, PoseConstraint::Source::Registration, 0.01, deg_to_rad(0.2));
        }
    }
    // Image 5's registration against image 4, 20 cm and 2 deg off.
    const auto wrong = std::find_if(c.begin(), c.end(), [](const PoseConstraint& e) {
        return e.a == 4 && e.b == 5 && e.source == PoseConstraint::Source::Registration;
    });
    Eigen::Isometry3d fault = Eigen::Isometry3d::Identity();
    fault.linear() = Eigen::AngleAxisd(deg_to_rad(2.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    fault.translation() = Eigen::Vector3d(0.2, 0.0, 0.0);
    wrong->T_a_b = wrong->T_a_b * fault;
    const std::size_t wrong_index = static_cast<std::size_t>(wrong - c.begin());

    const auto worst = [&](const std::vector<Eigen::Isometry3d>& poses) {
        double m = 0.0;
        for (int k = 0; k < 10; ++k) m = std::max(m, (truth[k].inverse() * poses[k]).translation().norm());
        return m;
    };
    PoseGraphParams plain;
    plain.information_floor = 0;
    const PoseGraphResult bent = optimise_pose_graph(truth, c, plain);
    ASSERT_TRUE(bent.converged) << bent.message;
    PoseGraphParams robust = plain;
    robust.outlier_chi2 = 16.3;
    const PoseGraphResult r = optimise_pose_graph(truth, c, robust);
    ASSERT_TRUE(r.converged) << r.message;
    std::printf("worst pose error: %.4f m plain, %.4f m with the outlier test (chi-square of the wrong edge %.0f)\n",
                worst(bent.T_map_scan), worst(r.T_map_scan), r.chi2[wrong_index]);
    EXPECT_GT(worst(bent.T_map_scan), 0.02);
    EXPECT_LT(worst(r.T_map_scan), 0.01);
    ASSERT_EQ(r.rejected.size(), c.size());
    for (std::size_t k = 0; k < c.size(); ++k) EXPECT_EQ(r.rejected[k], k == wrong_index) << k;
    EXPECT_GT(r.chi2[wrong_index], robust.outlier_chi2);
    EXPECT_THROW(optimise_pose_graph(truth, c, [] { PoseGraphParams p; p.outlier_chi2 = -1; return p; }()),
                 std::invalid_argument);
}

// The floor caps what a registration claims to measure and leaves what it did not measure alone.
TEST(PoseGraph, AFlooredInformationIsNoMoreCertainThanTheFloor) {
    Matrix6d info = Matrix6d::Zero();
    info.diagonal() << 1e8, 1e8, 1e8, 1e9, 1e9, 0.0;  // nothing measured along z
    const Matrix6d f = floored_information(info, 0.01, 3.0);
    EXPECT_NEAR(f(3, 3), 1.0 / (1.0 / 1e9 + 1e-4), 1.0);       // sigma 1 cm
    EXPECT_NEAR(f(0, 0), 1.0 / (1.0 / 1e8 + 1e-4 / 9.0), 10.0);  // 1 cm at 3 m: 1/300 rad
    EXPECT_NEAR(f(5, 5), 0.0, 1e-9);
    // A weak measurement stays as it was.
    info.diagonal() << 1.0, 1.0, 1.0, 4.0, 4.0, 4.0;
    EXPECT_TRUE(floored_information(info, 0.01, 3.0).isApprox(info, 1e-3));
}

TEST(PoseGraph, ALoopIsSharedByInformation) {
    // A chain of 4 with a loop constraint that disagrees by 10 cm: a constraint 100 times more
    // certain takes a hundredth of the share of the others.
    std::vector<Eigen::Isometry3d> poses(4, Eigen::Isometry3d::Identity());
    for (int k = 0; k < 4; ++k) poses[k].translation().x() = k;
    std::vector<PoseConstraint> c;
    for (int k = 1; k < 4; ++k) {
        PoseConstraint e;
        e.a = k - 1, e.b = k, e.T_a_b = poses[k - 1].inverse() * poses[k];
        e.information = isotropic_information(k == 2 ? 0.001 : 0.01, 0.01);
        c.push_back(e);
    }
    PoseConstraint loop;
    loop.a = 0, loop.b = 3, loop.T_a_b.translation() = Eigen::Vector3d(3.1, 0, 0);
    loop.information = isotropic_information(0.01, 0.01);
    c.push_back(loop);
    PoseGraphParams params;
    params.information_floor = 0;
    const PoseGraphResult r = optimise_pose_graph(poses, c, params);
    ASSERT_TRUE(r.converged);
    const double step1 = r.T_map_scan[1].translation().x() - 0.0;
    const double step2 = r.T_map_scan[2].translation().x() - r.T_map_scan[1].translation().x();
    const double step3 = r.T_map_scan[3].translation().x() - r.T_map_scan[2].translation().x();
    EXPECT_NEAR(step1 - 1.0, step3 - 1.0, 1e-5);   // equal weights, equal shares
    // The shares go with the variances: 1e-6 against 1e-4.
    EXPECT_NEAR((step2 - 1.0) / (step1 - 1.0), 0.01, 1e-3);
    EXPECT_NEAR(r.T_map_scan[3].translation().x(), 3.0 + 0.1 * 2 / 3, 1e-3);
    EXPECT_THROW(optimise_pose_graph(poses, {PoseConstraint{0, 7}}), std::invalid_argument);
}

}  // namespace
}  // namespace nbv
