#pragma once
// summary.json of an exploration session: the outcome, the figures, rooms, doors, blacklisted
// goals and the mode log.
#include <nlohmann/json.hpp>

#include "nbv/engine/exploration/mission.hpp"

namespace nbv::station {

struct RunFacts {
    std::string world;
    Pose2 start{};
    std::uint64_t seed = 1;
    std::string robot;  ///< the robot's name (its file is the session's robot.yaml)
    double compute_time_s = 0.0;
};

nlohmann::json exploration_summary(const Mission& mission, const RunFacts& facts);
nlohmann::json to_json(const LogEntry& entry);

}  // namespace nbv::station
