// The mission's devices: requests that fail as data (a timeout tried again, a device lost), and
// the interrupt that cuts a scan or motion short from another thread.
#include <sstream>

#include "nbv/engine/exploration/mission.hpp"

namespace nbv {

void Mission::interrupt(const std::string& reason) {
    {
        const std::lock_guard<std::mutex> lock(interrupt_mutex_);
        if (interrupt_requested_) return;
        interrupt_reason_ = reason;
        interrupt_requested_ = true;
    }
    scanner_.interrupt();
    base_.interrupt();
}

void Mission::end_on_device(const char* what, DeviceStatus status, const std::string& detail) {
    if (finished()) return;
    if (status == DeviceStatus::Interrupted) {
        std::string reason;
        {
            const std::lock_guard<std::mutex> lock(interrupt_mutex_);
            reason = interrupt_reason_;
        }
        stop(reason + " (" + what + ": " + detail + ")");
        return;
    }
    std::ostringstream text;
    text << what << ": " << to_string(status);
    if (!detail.empty()) text << " (" << detail << ")";
    if (status == DeviceStatus::Timeout) text << ", " << params_.device_retries + 1 << " times in a row";
    text << "; the mission ends with the session written";
    end_with(MissionEnd::DeviceFault, text.str());
    log(MissionEvent::Device, end_reason_);
}

std::optional<DepthImage> Mission::acquire_image() {
    for (int attempt = 0;; ++attempt) {
        Acquisition a = scanner_.acquire();
        if (a.ok()) return std::move(a.image);
        if (a.status == DeviceStatus::Timeout && attempt < params_.device_retries && !interrupted()) {
            log(MissionEvent::Device, "the scanner: timeout (" + a.detail + "); trying again");
            continue;
        }
        end_on_device("the scanner", interrupted() ? DeviceStatus::Interrupted : a.status, a.detail);
        return std::nullopt;
    }
}

MotionResult Mission::command_base(const std::function<MotionResult()>& request) {
    for (int attempt = 0;; ++attempt) {
        MotionResult r = request();
        if (r.status == DeviceStatus::Ok) return r;
        if (r.status == DeviceStatus::Timeout && r.moved_m == 0.0 && attempt < params_.device_retries && !interrupted()) {
            log(MissionEvent::Device, "the base: timeout (" + r.reason + "); trying again");
            continue;
        }
        end_on_device("the base", interrupted() ? DeviceStatus::Interrupted : r.status, r.reason);
        return r;
    }
}

}  // namespace nbv
