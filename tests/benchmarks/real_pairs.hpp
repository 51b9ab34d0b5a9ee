#pragma once
// The real pairs of ../shared/data the peer benchmarks share: the PCL tutorial's two room scans
// (no surveyed truth: a result is judged by the share of overlapping source points within 5 cm
// of the target surface and by its distance to ours) and the 3DTK corridor (each scan onto the
// one before, from the recorded relative pose; judged by how far apart the floors and walls lie).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cloud_metrics.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/registration/icp.hpp"
#include "nbv/engine/registration/point_normals.hpp"
#include "test_worlds.hpp"

namespace nbv::benchmarks {

struct RoomPair {
    drivers::RecordedScan target, source;
    SurfelCloud target_surfels, source_surfels;  // for the metric only
    Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
};

inline const RoomPair& room() {
    static const RoomPair pair = [] {
        RoomPair p;
        const auto dir = testing::shared_data_dir() / "pcl_room";
        p.target = drivers::read_pcd(dir / "room_scan1.pcd");
        p.source = drivers::read_pcd(dir / "room_scan2.pcd");
        p.target_surfels = surfels_from_points(p.target.points, {}, {}, {}, Eigen::Vector3f::Zero());
        p.source_surfels = surfels_from_points(p.source.points, {}, {}, {}, Eigen::Vector3f::Zero());
        p.guess.linear() = Eigen::AngleAxisd(0.6931, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        p.guess.translation() = Eigen::Vector3d(1.79387, 0.720047, 0);
        return p;
    }();
    return pair;
}

inline Eigen::Isometry3d& ours_result() {
    static Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    return T;
}

// The rotation angle of T, well defined near the identity too.
inline double angle_deg(const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    return rad_to_deg(2 * std::atan2(q.vec().norm(), std::abs(q.w())));
}

inline void report(benchmark::State& state, const Eigen::Isometry3d& T) {
    const RoomPair& p = room();
    const auto share = testing::share_near_surface(p.target_surfels, p.source_surfels, T, 0.05, 0.5);
    const Eigen::Isometry3d d = ours_result().inverse() * T;
    state.counters["share_5cm"] = share.share();
    state.counters["vs_ours_cm"] = 100 * d.translation().norm();
    state.counters["vs_ours_deg"] = angle_deg(d);
}

// The 3DTK corridor (../shared/data/3dtk_corridor): each scan onto the one before, from the
// recorded relative pose. The counters give each result's correction of the recorded pose
// (translation, angle, and its pitch: the rotation about the scan's y axis, ours) and the
// distance between the two results.
struct CorridorPair {
    drivers::RecordedScan target, source;
    SurfelCloud target_surfels, source_surfels;  // for the metric only
    Eigen::Isometry3d recorded = Eigen::Isometry3d::Identity();  // T_target_source
};

// Surfels of a 3DTK scan: normals from the cell moments within 0.15 m (as the test does).
inline SurfelCloud corridor_surfels(const std::vector<Eigen::Vector3f>& points) {
    NormalEstimationParams normals;
    normals.radius_m = 0.15;
    return surfels_from_points(points, {}, {}, {}, Eigen::Vector3f::Zero(), normals);
}

inline const std::vector<CorridorPair>& corridor() {
    static const std::vector<CorridorPair> pairs = [] {
        const auto dir = testing::shared_data_dir() / "3dtk_corridor";
        std::vector<drivers::RecordedScan> scans;
        for (const char* name : {"scan000.3d", "scan001.3d", "scan002.3d"})
            scans.push_back(drivers::read_3dtk_scan(dir / name));
        std::vector<CorridorPair> out;
        for (std::size_t i = 1; i < scans.size(); ++i) {
            CorridorPair p;
            p.target = scans[i - 1], p.source = scans[i];
            p.target_surfels = corridor_surfels(p.target.points);
            p.source_surfels = corridor_surfels(p.source.points);
            p.recorded = scans[i - 1].T_map_scan->inverse() * *scans[i].T_map_scan;
            out.push_back(std::move(p));
        }
        return out;
    }();
    return pairs;
}

inline std::vector<Eigen::Isometry3d>& corridor_ours() {
    static std::vector<Eigen::Isometry3d> results;
    return results;
}

inline void report_corridor(benchmark::State& state, const CorridorPair& pair, const Eigen::Isometry3d& T,
                     const Eigen::Isometry3d* ours) {
    const Eigen::Isometry3d correction = pair.recorded.inverse() * T;
    state.counters["corr_cm"] = 100 * correction.translation().norm();
    state.counters["corr_deg"] = angle_deg(correction);
    // Pitch of the scan relative to the one before (about y, ours), recorded and registered.
    const auto pitch_deg = [](const Eigen::Isometry3d& X) {
        return rad_to_deg(std::asin(std::clamp(-X.linear()(2, 0), -1.0, 1.0)));
    };
    state.counters["pitch_deg"] = pitch_deg(T);
    state.counters["pitch_rec_deg"] = pitch_deg(pair.recorded);
    auto share = testing::share_near_surface(pair.target_surfels, pair.source_surfels, T, 0.05, 0.3);
    state.counters["share_5cm"] = share.share();
    state.counters["median_mm"] = 1000 * share.median_m();
    // The same for the floor and ceiling and for the walls alone: where a wrong pitch shows.
    for (const auto kind : {testing::SurfaceKind::FloorAndCeiling, testing::SurfaceKind::Walls}) {
        const SurfelCloud part = testing::surfaces_of_kind(pair.source_surfels, T, kind);
        auto s = testing::share_near_surface(pair.target_surfels, part, T, 0.05, 0.3);
        state.counters[kind == testing::SurfaceKind::Walls ? "walls_mm" : "floor_mm"] = 1000 * s.median_m();
    }
    if (ours != nullptr) {
        const Eigen::Isometry3d d = ours->inverse() * T;
        state.counters["vs_ours_cm"] = 100 * d.translation().norm();
        state.counters["vs_ours_deg"] = angle_deg(d);
    }
}

// Ours on the room pair, end to end from the points (normals, pyramid, registration), from the
// tutorial's guess; the result is kept for the peers' distance to ours.
inline void run_ours_on_room(benchmark::State& state, const IcpParams& params = {}) {
    const RoomPair& p = room();
    IcpResult r;
    for (auto _ : state) {
        const SurfelCloud t = surfels_from_points(p.target.points, {}, {}, {}, Eigen::Vector3f::Zero());
        const SurfelCloud s = surfels_from_points(p.source.points, {}, {}, {}, Eigen::Vector3f::Zero());
        r = register_icp(t, s, p.guess, params);
    }
    ours_result() = r.T_target_source;
    state.counters["accepted"] = r.accepted();
    report(state, r.T_target_source);
}

// Ours on the corridor's pair state.range(0), end to end, from the recorded pose; kept likewise.
inline void run_ours_on_corridor(benchmark::State& state, const IcpParams& params = {}) {
    const auto index = static_cast<std::size_t>(state.range(0));
    const CorridorPair& pair = corridor().at(index);
    IcpResult r;
    for (auto _ : state) {
        r = register_icp(corridor_surfels(pair.target.points), corridor_surfels(pair.source.points),
                         pair.recorded, params);
    }
    corridor_ours().resize(corridor().size());
    corridor_ours()[index] = r.T_target_source;
    state.counters["accepted"] = r.accepted();
    report_corridor(state, pair, r.T_target_source, nullptr);
}

}  // namespace nbv::benchmarks
