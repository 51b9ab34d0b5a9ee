#include "nbv/engine/sensors.hpp"

namespace nbv {

const char* to_string(DeviceStatus status) {
    switch (status) {
        case DeviceStatus::Ok: return "ok";
        case DeviceStatus::Interrupted: return "interrupted";
        case DeviceStatus::Timeout: return "timeout";
        case DeviceStatus::DeviceLost: return "device lost";
    }
    return "?";
}

}  // namespace nbv
