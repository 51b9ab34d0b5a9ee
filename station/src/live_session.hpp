#pragma once
// The session of a running exploration, kept on disk as the mission goes, so that a mission
// killed at any moment (kill -9, a power cut) leaves a session that review, render, export and
// evaluate read, and that `explore --resume` continues:
//
// - after every image: images/NAME.ply (and images/NAME.jpg, the camera's picture that
//   coloured it, where there was one), then journal.jsonl's record of it, poses.json and
//   truth.json where the robot is simulated (each file replaced atomically, flushed to the disk
//   before its rename);
// - after every executed proposal: the mission log's new entries (proposals, outcomes, operator
//   actions) into journal.jsonl, then summary.json ("end": "running") and the grid files.
//
// journal.jsonl (one JSON object per line, appended and flushed, a torn last line ignored):
//   {"kind": "begin", "format": "nbv-session-journal", "version": 1, "options": {...}}
//   {"kind": "image", "index": 0, "name": "scan000", "t_s": 10.0, "registered": true,
//    "T_map_scan": [16 numbers, row-major], "truth": {"x": .., "y": .., "yaw_deg": ..} (simulated)}
//   {"kind": "log", "entry": {as summary.json's log}}
//   {"kind": "step", "t_s": .., "images": .., "path_length_m": ..}
//   {"kind": "resume", "images": ..}   (explore --resume went on from here)
//   {"kind": "end", "t_s": .., "end": "finished"}
//
// resume.json (replaced after every image and step, before the image's journal record): the
// mission's checkpoint (checkpoint_json.hpp; its planner as the last step left it) and
// the robot's state: the simulator's, or on devices the base's last odometry report (no truth):
// {"format": "nbv-session-checkpoint", "version": 1, "mission": {...},
//  "simulator": {"true_pose": [x, y, yaw_rad], "counters": {...}, "truth": [as truth.json's]}}
//  or ... "devices": {"base": {"pose": [x, y, yaw_rad], "clock_s": ..}}} (the serial base's last
//  report), or ... "ros": {"odom": [x, y, yaw_rad]}} (a ROS robot's).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "exploration_summary.hpp"
#include "nbv/drivers/io/journal_files.hpp"
#include "nbv/engine/exploration/mission.hpp"

namespace nbv::station {

class LiveSession {
public:
    /// Begins the session in `folder` (a fresh partial session folder with images/): robot.yaml
    /// and the journal's begin record with `options` (what a resume needs to go on the same way).
    /// Throws InputError naming the file that cannot be written.
    LiveSession(std::filesystem::path folder, const nlohmann::json& options, const RobotDescription& robot);
    /// Goes on writing the unfinished session in `folder` (explore --resume): the journal gets a
    /// resume record, the truth so far is `truth` (resume.json's).
    LiveSession(std::filesystem::path folder, nlohmann::json truth, std::size_t images);

    /// An image just taken and registered: its PLY, its journal record, poses.json, truth.json.
    /// `truth`: the simulated robot's true pose (nullopt on real devices: no truth.json, no truth
    /// in the journal); `robot_state`: ExploreRig::checkpoint_state(), for resume.json.
    void add_image(const Mission& mission, const TakenImage& image, const std::optional<Pose2>& truth,
                   const nlohmann::json& robot_state);
    /// After an executed proposal: the log's new entries and the session's state files.
    void step(const Mission& mission, const RunFacts& facts, const nlohmann::json& robot_state);
    /// The session's files as the mission ended (summary, poses, grid and its pictures); returns
    /// the summary written.
    nlohmann::json finish(const Mission& mission, const RunFacts& facts);

    const std::filesystem::path& folder() const { return folder_; }
    /// Wall time spent writing the session so far (the journal's and the files' cost).
    double write_seconds() const { return write_s_; }

private:
    void append(const nlohmann::json& record);
    void write_poses(const Mission& mission);
    void write_checkpoint(const Mission& mission, const nlohmann::json& robot_state);
    nlohmann::json write_state(const Mission& mission, const RunFacts& facts);

    std::filesystem::path folder_;
    drivers::JournalWriter journal_;
    nlohmann::json truth_ = nlohmann::json::array();
    std::size_t logged_ = 0;  ///< log entries already in the journal
    nlohmann::json planner_;  ///< the planner's checkpoint as the last step left it (null: none yet)
    double write_s_ = 0.0;
};

}  // namespace nbv::station
