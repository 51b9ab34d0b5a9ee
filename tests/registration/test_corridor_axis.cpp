// Freiburg 52's plain corridor (one material, nothing along it but a few door jambs): the
// remission term must not invent a constraint along the axis out of the sensor's noise. See
// tests/support/freiburg_corridor.hpp and corridor_axis_benchmarks (which also runs PCL GICP).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "freiburg_corridor.hpp"
#include "nbv/engine/exploration/mission.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv {
namespace {

TEST(CorridorAxis, SignificantRemissionLeavesAPlainCorridorsAxisToTheGuess) {
    const testing::CorridorScene& scene = testing::freiburg_corridor_scene();
    IcpParams params = MissionParams{}.map.icp;  // the mission's: keeps the guess where unconstrained
    params.remission_gradient_min_f = 4.0;
    for (double offset_m : {0.0, 0.2, -0.2}) {
        SCOPED_TRACE("start " + std::to_string(offset_m) + " m along the corridor");
        Eigen::Isometry3d start = scene.T_map_source;
        start.translation().x() += offset_m;
        const IcpResult r = register_icp(scene.model, scene.source, start, params);
        const Eigen::Vector3d e = r.T_target_source.translation() - scene.T_map_source.translation();
        EXPECT_TRUE(r.converged) << r.failure;
        EXPECT_GE(r.degenerate_directions, 1);
        EXPECT_NEAR(e.x(), offset_m, 0.03);            // the guess kept along the axis
        EXPECT_LT(std::hypot(e.y(), e.z()), 0.01);     // and the rest solved
        EXPECT_LT(rad_to_deg(Eigen::AngleAxisd(r.T_target_source.linear() * scene.T_map_source.linear().transpose()).angle()), 0.2);
    }
}

TEST(CorridorAxis, ANegativeSignificanceIsRefused) {
    const testing::CorridorScene& scene = testing::freiburg_corridor_scene();
    IcpParams bad;
    bad.remission_gradient_min_f = -1.0;
    try {
        register_icp(scene.model, scene.source, scene.T_map_source, bad);
        FAIL() << "a negative remission_gradient_min_f was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("remission_gradient_min_f"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace nbv
