#include "nbv/drivers/sim/simulated_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <sstream>

#include "sim_state.hpp"

namespace nbv::drivers {
namespace {

void validate(const SimulationConfig& c) {
    const auto& g = c.scanner.geometry;
    if (!(g.alpha_step_rad > 0 && g.beta_step_rad > 0 && g.cone_rad > 0 &&
          g.cone_rad <= deg_to_rad(180.0) + 1e-9 && g.beta_span_rad > 0)) {
        throw std::invalid_argument("scanner: steps and cone must be positive, cone at most 180 deg");
    }
    if (!(g.max_range_m > g.min_range_m && g.min_range_m >= 0)) {
        throw std::invalid_argument("scanner: need 0 <= min_range_m < max_range_m");
    }
    if (!(c.pace >= 0 && std::isfinite(c.pace))) throw std::invalid_argument("simulation: pace must be >= 0");
    if (!(c.counters.clock_s >= 0 && std::isfinite(c.counters.clock_s))) {
        throw std::invalid_argument("simulation: the clock must start at a finite time >= 0");
    }
    if (c.scanner.range_noise_sigma_m < 0 || c.scanner.remission_noise_sigma < 0) {
        throw std::invalid_argument("scanner: noise must not be negative");
    }
    if (!(c.base.max_speed_mps > 0 && c.base.max_speed_mps <= 1.5)) {
        throw std::invalid_argument("base: max_speed_mps must be in (0, 1.5] (the platform's limit)");
    }
    if (!(c.base.max_turn_rate_rad_s > 0)) {
        throw std::invalid_argument("base: max_turn_rate_rad_s must be positive");
    }
}

}  // namespace

SimulationConfig simulation_for(const RobotDescription& robot, std::uint64_t seed) {
    SimulationConfig c;
    c.seed = seed;
    c.base.max_speed_mps = robot.max_speed_mps;
    c.base.max_turn_rate_rad_s = robot.max_turn_rate_rad_s;
    c.base.distance_noise_per_m = robot.odometry.distance_sigma_per_m;
    c.base.heading_drift_rad_per_m = robot.odometry.heading_sigma_rad_per_m;
    c.base.turn_noise = robot.odometry.turn_sigma_per_rad;
    c.scanner.image_duration_s = robot.image_time_s;
    return c;
}

SimulatedRobot::State::State(const WorldMesh& w, const RobotDescription& r,
                             const SimulationConfig& c)
    : world(w), caster(w), obstacles(w, r.height_m), robot(r), config(c),
      floor_z(w.floor_z()) {}

std::string SimulatedRobot::placement_problem(const ObstacleMap& map, const Pose2& pose,
                                              double footprint_radius_m) {
    std::ostringstream message;
    if (!map.inside(pose.translation())) {
        message << "pose (" << pose.x_m << ", " << pose.y_m << ") is outside the world";
        return message.str();
    }
    const double clearance = map.clearance_m(pose.translation());
    if (clearance < footprint_radius_m) {
        message << "pose (" << pose.x_m << ", " << pose.y_m << ") is in or too near an obstacle: "
                << "clearance " << clearance << " m < robot radius " << footprint_radius_m << " m";
    }
    return message.str();
}

SimulatedRobot::SimulatedRobot(const WorldMesh& world, const Pose2& start,
                               const RobotDescription& robot, const SimulationConfig& config) {
    validate(config);
    state_ = std::make_unique<State>(world, robot, config);
    const std::string problem =
        placement_problem(state_->obstacles, start, robot.footprint_radius_m);
    if (!problem.empty()) throw std::invalid_argument(problem);
    state_->true_pose = start;
    state_->odometry = start;
    state_->clock_s = config.counters.clock_s;
    state_->images_taken = config.counters.images;
    state_->frames_taken = config.counters.frames;
    state_->motions = config.counters.motions;
    state_->scanner = std::make_unique<SimulatedScanner>(*state_);
    state_->camera = std::make_unique<SimulatedCamera>(*state_);
    state_->base = std::make_unique<SimulatedBase>(*state_);
}

SimulatedRobot::~SimulatedRobot() = default;

double SimulatedRobot::State::pass(double duration_s, double spent_s) const {
    if (interrupted) return 0.0;
    if (!(config.pace > 0) || !(duration_s > 0)) return 1.0;
    using clock = std::chrono::steady_clock;
    const double wall_s = duration_s * config.pace;
    const auto begin = clock::now() - std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(spent_s));
    for (;;) {
        const double elapsed = std::chrono::duration<double>(clock::now() - begin).count();
        if (interrupted) return std::clamp(elapsed / wall_s, 0.0, 1.0 - 1e-9);
        if (elapsed >= wall_s) return 1.0;
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(0.02, wall_s - elapsed)));
    }
}

const SimFault* SimulatedRobot::State::fault_at(const std::vector<SimFault>& faults, std::uint64_t at) {
    for (const SimFault& f : faults) {
        if (f.at == at && f.status != DeviceStatus::Ok) return &f;
    }
    return nullptr;
}

DepthScanner& SimulatedRobot::scanner() { return *state_->scanner; }
Camera& SimulatedRobot::camera() { return *state_->camera; }
MobileBase& SimulatedRobot::base() { return *state_->base; }
Pose2 SimulatedRobot::true_pose() const { return state_->true_pose; }
SimulationCounters SimulatedRobot::counters() const {
    return {state_->clock_s, state_->images_taken, state_->frames_taken, state_->motions};
}
const std::vector<std::uint8_t>& SimulatedRobot::last_mixed_truth() const {
    return state_->last_mixed;
}
const ObstacleMap& SimulatedRobot::obstacles() const { return state_->obstacles; }

}  // namespace nbv::drivers
