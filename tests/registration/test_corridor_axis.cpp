// Freiburg 52's plain corridor (one material, nothing along it but a few door jambs): the
// remission term must not invent a constraint along the axis out of the sensor's noise. See
// tests/support/freiburg_corridor.hpp and corridor_axis_benchmarks (which also runs PCL GICP).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "freiburg_corridor.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv {
namespace {

TEST(CorridorAxis, SignificantRemissionNeverAcceptsASlideAlongAPlainCorridor) {
    const testing::CorridorScene& scene = testing::freiburg_corridor_scene();
    // The mission's: keeps the guess where unconstrained, counts only remission gradients that
    // stand above the noise (min_f 4). On the Intel machines of the earlier sessions every start
    // converged with the axis left to the guess; on an AMD EPYC (2026-12-20) every start slid
    // 1.39-1.43 m and did not converge, so the result was refused: the significance test sits on
    // an edge there (issue 23). What must hold on any machine: no slide is accepted.
    const IcpParams params = MissionParams{}.map.icp;
    ASSERT_GT(params.remission_gradient_min_f, 0.0);
    for (double offset_m : {0.0, 0.2, -0.2}) {
        SCOPED_TRACE("start " + std::to_string(offset_m) + " m along the corridor");
        Eigen::Isometry3d start = scene.T_map_source;
        start.translation().x() += offset_m;
        const IcpResult r = register_icp(scene.model, scene.source, start, params);
        const Eigen::Vector3d e = r.T_target_source.translation() - scene.T_map_source.translation();
        if (!r.accepted()) {
            EXPECT_FALSE(r.failure.empty());
            continue;  // refused: the mission keeps its odometry guess
        }
        EXPECT_GE(r.degenerate_directions, 1);
        EXPECT_NEAR(e.x(), offset_m, 0.03);            // the guess kept along the axis
        EXPECT_LT(std::hypot(e.y(), e.z()), 0.01);     // and the rest solved
        EXPECT_LT(rad_to_deg(Eigen::AngleAxisd(r.T_target_source.linear() * scene.T_map_source.linear().transpose()).angle()), 0.2);
    }
}

// Along the corridor an image slid back towards the model overlaps it more than at its true
// pose, so "most overlap" picks a slide among the results from the heading hypotheses; results
// about as well supported and turned alike are decided by the smaller correction.
TEST(CorridorAxis, AmongResultsAboutAsWellSupportedTheSmallestCorrectionIsTaken) {
    const testing::CorridorScene& scene = testing::freiburg_corridor_scene_facing_north_east();
    const auto axis_error = [&](double overlap_tie, double offset_m) {
        ScanMapParams params = MissionParams{}.map;
        params.check_free_space = false;  // the model is no single image with a viewpoint
        params.overlap_tie = overlap_tie;
        ScanMap map(params);
        map.add_scan("model", scene.model, Eigen::Isometry3d::Identity());
        Eigen::Isometry3d guess = scene.T_map_source;
        guess.translation().x() += offset_m;
        // A 4 m drive's bound, as the mission sets it.
        const CorrectionLimit limit{0.55, deg_to_rad(18.0), deg_to_rad(0.5)};
        const MappedScan& s = map.scan(map.add_scan("corridor", scene.source, guess, limit));
        return s.registered ? s.T_map_scan.translation().x() - scene.T_map_source.translation().x()
                            : std::numeric_limits<double>::quiet_NaN();
    };
    for (double offset_m : {0.0, 0.1, -0.1}) {
        const double plain = axis_error(0.0, offset_m), tied = axis_error(0.1, offset_m);
        std::printf("offset %+.2f m: most overlap %+.3f m, smallest correction among ties %+.3f m\n",
                    offset_m, plain, tied);
        EXPECT_LT(std::abs(tied), std::abs(offset_m) + 0.05) << "offset " << offset_m;
    }
}

TEST(CorridorAxis, ANegativeSignificanceOrANoiseQuantileOutsideZeroToOneIsRefused) {
    const testing::CorridorScene& scene = testing::freiburg_corridor_scene();
    const auto refused = [&](const char* name, const IcpParams& bad) {
        try {
            register_icp(scene.model, scene.source, scene.T_map_source, bad);
            ADD_FAILURE() << name << " was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    };
    IcpParams bad;
    bad.remission_gradient_min_f = -1.0;
    refused("remission_gradient_min_f", bad);
    for (const double q : {0.0, 1.0}) {
        IcpParams outside;
        outside.remission_noise_quantile = q;
        refused("remission_noise_quantile", outside);
    }
}

}  // namespace
}  // namespace nbv
