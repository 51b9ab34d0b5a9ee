#pragma once
// A finished (or partial) session served by the web station for review: its model, grid, doors,
// path and log as the live station shows them; nothing to command.
#include <condition_variable>
#include <filesystem>
#include <mutex>

#include "web/station_backend.hpp"

namespace nbv::station {

class ReviewBackend final : public StationBackend {
public:
    /// Loads the session (drivers::FileError naming the file for anything malformed) and rebuilds
    /// its grid from the registered images.
    explicit ReviewBackend(const std::filesystem::path& session);

    std::shared_ptr<const StationSnapshot> snapshot() const override { return snapshot_; }
    nlohmann::json state() const override;
    std::optional<Proposal> pending() const override { return std::nullopt; }
    std::uint64_t wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) const override;
    bool commandable() const override { return false; }
    ActionResult approve() override { return refused(); }
    ActionResult override_view(const Pose2&) override { return refused(); }
    ActionResult decide_door(int, bool) override { return refused(); }
    ActionResult pause() override { return refused(); }
    ActionResult resume() override { return refused(); }
    ActionResult stop() override { return refused(); }
    void shut_down() override;

private:
    static ActionResult refused() { return {409, "this station reviews a finished session: there is nothing to command"}; }

    std::shared_ptr<const StationSnapshot> snapshot_;
    mutable std::mutex mutex_;
    mutable std::condition_variable down_;
    bool shut_down_ = false;
};

}  // namespace nbv::station
