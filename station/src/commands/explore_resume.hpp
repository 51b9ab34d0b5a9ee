#pragma once
// `explore --resume SESSION`: what an unfinished session (SESSION.partial, left by a mission
// whose process died) holds to go on: the run's options from journal.jsonl's begin record, the
// robot from robot.yaml, and from resume.json the mission's checkpoint with each image's points
// read back from images/, and the simulator's state (on devices: the base's odometry report at
// the checkpoint, so that a motion after it, which the base counted, is not lost).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "nbv/drivers/base/line_base.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/mission_checkpoint.hpp"
#include "nbv/engine/robot_description.hpp"
#include "run_options.hpp"

namespace nbv::station {

struct ResumePoint {
    std::filesystem::path partial;  ///< the unfinished session's folder
    RunOptions options;
    RobotDescription robot;
    MissionCheckpoint checkpoint;
    std::vector<SurfelCloud> clouds;  ///< one per checkpoint image
    Pose2 true_pose{};                    ///< the simulator's (not on devices)
    drivers::SimulationCounters counters;  ///< the simulator's (not on devices)
    /// On devices: the base's odometry report when the checkpoint was taken.
    std::optional<drivers::BaseReading> base_reading;
    /// On a ROS robot: its odometry's pose when the checkpoint was taken.
    std::optional<Pose2> ros_odometry;
    nlohmann::json truth = nlohmann::json::array();  ///< truth.json's images so far (none on devices)
    double compute_time_s = 0.0;  ///< what the runs before spent (summary.json's, where there is one)
};

/// An image's points as the mission took them, from its PLY (points, normals, remission,
/// colours); throws InputError naming the file where one is missing or malformed.
SurfelCloud read_image_cloud(const std::filesystem::path& ply);
/// A session's resume.json (format and version checked), nullopt where there is none; throws
/// InputError naming the file where it cannot be read or is no checkpoint.
std::optional<nlohmann::json> read_checkpoint_file(const std::filesystem::path& file);

/// Reads what `session`'s unfinished folder holds (a session that ended stopped or with a device
/// fault is moved back to SESSION.partial first); throws InputError naming what is missing or
/// malformed (no unfinished session, no checkpoint yet, a missing image).
ResumePoint read_resume_point(const std::filesystem::path& session);

/// The simulator's state for resume.json: the true pose and the counters.
nlohmann::json simulator_json(const drivers::SimulatedRobot& sim);

}  // namespace nbv::station
