#pragma once
// Shared state of the simulated robot's parts (private to drivers/src/sim).
#include <atomic>
#include <optional>

#include "nbv/drivers/sim/simulated_robot.hpp"

namespace nbv::drivers {

class SimulatedScanner;
class SimulatedCamera;
class SimulatedBase;

struct SimulatedRobot::State {
    const WorldMesh& world;
    RayCaster caster;
    ObstacleMap obstacles;
    RobotDescription robot;
    SimulationConfig config;
    float floor_z = 0.0f;
    Pose2 true_pose;
    Pose2 odometry;  ///< in the start frame
    double clock_s = 0.0;
    std::uint64_t images_taken = 0;
    std::uint64_t frames_taken = 0;
    std::uint64_t motions = 0;
    std::vector<std::uint8_t> last_mixed;
    std::unique_ptr<SimulatedScanner> scanner;
    std::unique_ptr<SimulatedCamera> camera;
    std::unique_ptr<SimulatedBase> base;
    std::atomic<bool> interrupted{false};  ///< interrupt() was called (sticky)

    /// Lets `duration_s` of simulated time pass in config.pace wall time, in short slices, and
    /// returns the share of it that passed before an interrupt (1: all of it; 0 at once where
    /// interrupted already). `spent_s` of wall time already went into the request.
    double pass(double duration_s, double spent_s = 0.0) const;
    /// The fault configured for request number `at` among `faults`, if any.
    static const SimFault* fault_at(const std::vector<SimFault>& faults, std::uint64_t at);

    State(const WorldMesh& w, const RobotDescription& r, const SimulationConfig& c);
    Eigen::Isometry3d T_world_robot() const { return true_pose.to_isometry(floor_z); }
};

/// Stream ids that keep the scanner's, camera's and base's random draws apart.
enum class RandomStream : std::uint64_t { Scanner = 1, Camera = 2, Base = 3 };
inline std::uint64_t stream_id(RandomStream s, std::uint64_t count, std::uint64_t part) {
    return (static_cast<std::uint64_t>(s) << 56) ^ (count << 24) ^ part;
}

class SimulatedScanner final : public DepthScanner {
public:
    explicit SimulatedScanner(SimulatedRobot::State& s) : s_(s) {}
    const RosiGeometry& geometry() const override { return s_.config.scanner.geometry; }
    Acquisition acquire() override;
    void interrupt() override { s_.interrupted = true; }

private:
    SimulatedRobot::State& s_;
};

class SimulatedCamera final : public Camera {
public:
    explicit SimulatedCamera(SimulatedRobot::State& s) : s_(s) {}
    const PinholeCamera& intrinsics() const override { return s_.robot.camera; }
    RgbImage capture() override;

private:
    SimulatedRobot::State& s_;
};

class SimulatedBase final : public MobileBase {
public:
    explicit SimulatedBase(SimulatedRobot::State& s) : s_(s) {}
    MotionResult rotate(double angle_rad) override;
    MotionResult translate(double distance_m) override;
    Pose2 odometry() const override { return s_.odometry; }
    double time_s() const override { return s_.clock_s; }
    void interrupt() override { s_.interrupted = true; }

private:
    /// Drives straight by distance_m (already checked for collisions), the odometry noisy.
    MotionResult move(double distance_m);
    /// The interrupt, or the fault configured for this motion (counted), as a result; nullopt
    /// where the motion may go.
    std::optional<MotionResult> failure();
    SimulatedRobot::State& s_;
};

}  // namespace nbv::drivers
