#include "nbv/engine/exploration/mission_log.hpp"

namespace nbv {

const char* to_string(MissionEvent event) {
    switch (event) {
        case MissionEvent::Proposal: return "proposal";
        case MissionEvent::Outcome: return "outcome";
        case MissionEvent::Image: return "image";
        case MissionEvent::Operator: return "operator";
        case MissionEvent::Loop: return "loop";
        case MissionEvent::Relocalise: return "relocalise";
        case MissionEvent::LookBack: return "look back";
        case MissionEvent::Graph: return "graph";
        case MissionEvent::Bump: return "bump";
        case MissionEvent::BackOff: return "back off";
        case MissionEvent::Finished: return "finished";
        case MissionEvent::Stopped: return "stopped";
        case MissionEvent::Resumed: return "resumed";
        case MissionEvent::Device: return "device";
    }
    return "unknown";
}

}  // namespace nbv
