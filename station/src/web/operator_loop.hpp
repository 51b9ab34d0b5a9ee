#pragma once
// Supervised exploration: the mission runs on one thread (run()), and before each move it waits
// for the operator's decision, which arrives from other threads (the web server's) through the
// StationBackend actions. The mission itself is touched by its own thread only: actions that need
// it (an override is checked against the grid, a door refusal goes to the planner) are handed to
// that thread, which is idle while it waits, and answered from there. Pause, resume and stop set
// flags that the loop reads between moves; every action and its effect go into the mission log.
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>

#include "nbv/engine/exploration/mission.hpp"
#include "web/station_backend.hpp"

namespace nbv::station {

struct OperatorLoopOptions {
    bool auto_approve = false;  ///< approve every proposal without an operator (--auto)
    std::size_t log_tail = 60;  ///< log entries in /api/state
};

class OperatorLoop final : public StationBackend {
public:
    OperatorLoop(Mission& mission, OperatorLoopOptions options = {});

    /// Runs the mission on the calling thread until it ends (Finished, a limit, stop, or
    /// shut_down()); `on_step` sees each executed proposal and its outcome.
    void run(const std::function<void(const Proposal&, const Outcome&)>& on_step = {});
    /// Keeps a new image for the views; call it from the mission's on_image callback.
    void add_image(const TakenImage& image);
    /// When the latest move began (steady clock), for the approval-to-move benchmark.
    std::chrono::steady_clock::time_point last_move_started() const;

    std::shared_ptr<const StationSnapshot> snapshot() const override;
    nlohmann::json state() const override;
    std::optional<Proposal> pending() const override;
    std::uint64_t wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) const override;
    bool commandable() const override { return true; }
    ActionResult approve() override;
    ActionResult override_view(const Pose2& goal) override;
    ActionResult decide_door(int door, bool approve) override;
    ActionResult pause() override;
    ActionResult resume() override;
    ActionResult stop() override;
    void shut_down() override;

private:
    enum class Phase { Planning, Waiting, Executing, Paused, Ended };
    struct Command {
        enum class Kind { Approve, Override, Door } kind = Kind::Approve;
        Pose2 goal{};
        int door = -1;
        bool approve = true;
        std::promise<ActionResult> answer;
    };
    /// What the operator decided about a proposal.
    struct Decision {
        enum class Kind { Execute, Replan, Stop } kind = Kind::Stop;
        Proposal proposal;
        bool overridden = false;
    };

    Decision await_decision(const Proposal& proposal);
    /// Handles one operator command on the mission's thread: its answer, and a decision when it
    /// settles the proposal.
    std::optional<Decision> handle(const Command& command, const Proposal& proposal, ActionResult& answer);
    ActionResult submit(Command command);
    /// Under the lock: the pending decision is over; the next phase, and a 409 with `too_late`
    /// for any command still queued.
    void settle(Phase next, const std::string& too_late);
    void set_phase(Phase phase);  // under no lock; publishes
    void publish();               // the mission's thread only
    void flush_notes();           // the mission's thread only: queued operator notes -> the log
    void note(std::string text);  // any thread, under the lock
    const char* phase_name() const;  // under the lock

    Mission& mission_;
    OperatorLoopOptions options_;
    std::vector<std::shared_ptr<const drivers::RecordedScan>> images_;  // the mission's thread

    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    std::shared_ptr<const StationSnapshot> snapshot_;
    std::uint64_t version_ = 0;
    Phase phase_ = Phase::Planning;
    std::optional<Proposal> pending_;
    bool paused_ = false, stop_requested_ = false, shut_down_ = false;
    std::deque<Command> commands_;
    std::vector<std::string> notes_;
    std::chrono::steady_clock::time_point move_started_{};
};

}  // namespace nbv::station
