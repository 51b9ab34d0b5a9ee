#pragma once
// The simulated robot in a world mesh: the RoSi scanner, the camera and the differential-drive
// base behind the engine's sensor interfaces (nbv/engine/sensors.hpp). It keeps the truth (the
// true pose, the world) to itself: the engine sees only images and odometry. `true_pose()` and
// `last_mixed_truth()` exist for evaluation tools and tests.
//
// Same world, start, configuration and seed give the same outputs, bit for bit, whatever the
// number of threads: every image line and camera row draws from its own seeded stream.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "nbv/drivers/sim/obstacle_map.hpp"
#include "nbv/drivers/sim/ray_caster.hpp"
#include "nbv/engine/math/angles.hpp"
#include "nbv/engine/robot_description.hpp"
#include "nbv/engine/sensors.hpp"

namespace nbv::drivers {

/// A device failure to rehearse: request number `at` (0-based, counted over the simulation's
/// whole run, SimulationCounters included) ends with `status` instead of its result.
struct SimFault {
    std::uint64_t at = 0;
    DeviceStatus status = DeviceStatus::Timeout;
};

struct SimScannerConfig {
    RosiGeometry geometry{};
    double range_noise_sigma_m = 0.01;
    double remission_noise_sigma = 0.02;
    /// Width of the laser spot: where it straddles a depth edge the echo mixes both surfaces.
    double beam_footprint_rad = deg_to_rad(0.4);
    /// Returns that differ less than this between the spot's sides are not mixed.
    double mixed_min_gap_m = 0.05;
    double image_duration_s = 10.0;  ///< a RoSi image takes about 10 s on the real robot
    float body_remission = 0.12;     ///< the robot's dark housing
    std::vector<SimFault> faults;    ///< images that fail (counted by SimulationCounters::images)
};

struct SimCameraConfig {
    double noise_sigma = 2.0 / 255.0;  ///< pixel noise, in [0, 1] units
    double ambient = 0.75;             ///< shading: ambient + (1 - ambient) |cos(incidence)|
};

struct SimBaseConfig {
    double max_speed_mps = 1.5;            ///< the paper's platform; more is refused
    double max_turn_rate_rad_s = 1.0;
    double distance_noise_per_m = 0.02;    ///< odometry: sigma of distance error per metre
    double heading_drift_rad_per_m = deg_to_rad(1.0);  ///< sigma of heading error per metre
    double turn_noise = 0.01;              ///< sigma of turn error per radian turned
    double collision_step_m = 0.01;        ///< the path is checked at this spacing
    /// A translation that would collide drives up to the last checked position short of the
    /// obstacle and stops there, as a base with a bumper or a safety field does; false: it is
    /// refused without moving at all (the collision may lie metres ahead).
    bool stops_at_contact = true;
    std::vector<SimFault> faults;  ///< motions that fail (counted by SimulationCounters::motions)
};

/// The simulator's clock and the counts its random draws are keyed by (with the seed): a
/// simulation started with the counts another reached goes on with that one's draws.
struct SimulationCounters {
    double clock_s = 0.0;
    std::uint64_t images = 0;
    std::uint64_t frames = 0;
    std::uint64_t motions = 0;
};

struct SimulationConfig {
    SimScannerConfig scanner{};
    SimCameraConfig camera{};
    SimBaseConfig base{};
    std::uint64_t seed = 1;
    SimulationCounters counters{};  ///< where it starts: zero, or a resumed session's
    /// Wall seconds per simulated second of sensing and motion: 0 (default) as fast as the
    /// computer goes; 1 in real time (a 10 s image takes 10 s, as on the robot), where an
    /// interrupt() cuts a request short.
    double pace = 0.0;
};

/// The simulation of `robot` as its file describes it: its speed limits, its declared odometry
/// noise drawn by the base, its image time; the rest the defaults.
SimulationConfig simulation_for(const RobotDescription& robot, std::uint64_t seed);

class SimulatedRobot {
public:
    /// Throws std::invalid_argument for a bad configuration or a start pose outside the world or
    /// where the robot's footprint would overlap an obstacle.
    SimulatedRobot(const WorldMesh& world, const Pose2& start, const RobotDescription& robot,
                   const SimulationConfig& config = {});
    ~SimulatedRobot();

    DepthScanner& scanner();
    Camera& camera();
    MobileBase& base();

    // --- The truth, for evaluation tools and tests only. ---
    Pose2 true_pose() const;
    SimulationCounters counters() const;
    /// Per cell of the last depth image: 0 for a clean return, 1 where the simulator mixed two
    /// surfaces into a range more than mixed_min_gap_m from both, 2 where it mixed them into a
    /// range near one of them.
    const std::vector<std::uint8_t>& last_mixed_truth() const;
    const ObstacleMap& obstacles() const;

    /// Why the robot cannot stand at `pose` in this world, or an empty string if it can.
    static std::string placement_problem(const ObstacleMap& map, const Pose2& pose,
                                         double footprint_radius_m);

    struct State;

private:
    std::unique_ptr<State> state_;
};

}  // namespace nbv::drivers
