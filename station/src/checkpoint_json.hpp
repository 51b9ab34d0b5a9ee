#pragma once
// A mission's checkpoint (mission_checkpoint.hpp) as JSON, for SESSION/resume.json, and back.
// Every number is written so that it reads back exactly; an infinite bound as null.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "nbv/engine/exploration/mission_checkpoint.hpp"

namespace nbv::station {

nlohmann::json checkpoint_json(const MissionCheckpoint& checkpoint);

/// A planar pose as resume.json keeps every pose: [x_m, y_m, yaw_rad]; and back (json's
/// exceptions for anything else).
nlohmann::json pose2_json(const Pose2& pose);
Pose2 pose2_from_json(const nlohmann::json& j);
nlohmann::json planner_json(const PlannerCheckpoint& planner);

/// Throws InputError naming `file` and what is wrong where `j` is no checkpoint.
MissionCheckpoint checkpoint_from_json(const nlohmann::json& j, const std::filesystem::path& file);

}  // namespace nbv::station
