#include "web/operator_loop.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

#include "exploration_summary.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv::station {
using nlohmann::json;
namespace {

std::string where(const Pose2& p) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.2f, %.2f, %.0f deg)", p.x_m, p.y_m, rad_to_deg(p.yaw_rad));
    return text;
}

std::string describe(const Proposal& p) {
    switch (p.kind) {
        case Proposal::Kind::Scan: return "the view at " + where(p.goal);
        case Proposal::Kind::CrossDoor: return "crossing door " + std::to_string(p.door) + " to " + where(p.goal);
        case Proposal::Kind::Finish: return "finishing";
    }
    return "the proposal";
}

}  // namespace

OperatorLoop::OperatorLoop(Mission& mission, OperatorLoopOptions options) : mission_(mission), options_(options) {
    publish();
}

const char* OperatorLoop::phase_name() const {
    switch (phase_) {
        case Phase::Planning: return "planning";
        case Phase::Waiting: return paused_ ? "paused" : "waiting";
        case Phase::Executing: return "executing";
        case Phase::Paused: return "paused";
        case Phase::Ended: return "ended";
    }
    return "?";
}

json OperatorLoop::state() const {
    std::lock_guard lock(mutex_);
    json j = snapshot_->state;
    j["version"] = version_;
    j["model_version"] = snapshot_->model_version;
    j["phase"] = phase_name();
    j["paused"] = paused_;
    j["stop_requested"] = stop_requested_;
    j["auto"] = options_.auto_approve;
    j["pending"] = pending_ ? proposal_json(*pending_) : json(nullptr);
    return j;
}

std::optional<Proposal> OperatorLoop::pending() const {
    std::lock_guard lock(mutex_);
    return pending_;
}

std::uint64_t OperatorLoop::wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return version_ != seen || shut_down_; });
    return version_;
}

std::chrono::steady_clock::time_point OperatorLoop::last_move_started() const {
    std::lock_guard lock(mutex_);
    return move_started_;
}

void OperatorLoop::note(std::string text) {
    notes_.push_back(std::move(text));
    ++version_;
}

void OperatorLoop::flush_notes() {
    std::vector<std::string> notes;
    {
        std::lock_guard lock(mutex_);
        notes.swap(notes_);
    }
    for (const std::string& n : notes) mission_.log_operator(n);
}

void OperatorLoop::set_phase(Phase phase) {
    // The mission's part first: whoever sees the new phase sees the state that goes with it
    // (an "ended" with its end reason and the last log entries).
    publish();
    {
        std::lock_guard lock(mutex_);
        phase_ = phase;
        if (phase != Phase::Waiting) pending_.reset();
        ++version_;
    }
    changed_.notify_all();
}

void OperatorLoop::run(const std::function<void(const Proposal&, const Outcome&)>& on_step) {
    for (;;) {
        flush_notes();
        bool stop_now = false, pause_now = false, down = false;
        {
            std::lock_guard lock(mutex_);
            stop_now = stop_requested_, pause_now = paused_, down = shut_down_;
        }
        if (mission_.finished()) break;
        if (down) {
            mission_.stop("the station was shut down");
            break;
        }
        if (stop_now) {
            mission_.stop("stopped by the operator");
            break;
        }
        if (mission_.stop_at_limit()) break;
        if (pause_now) {
            set_phase(Phase::Paused);
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return !paused_ || stop_requested_ || shut_down_; });
            continue;
        }
        set_phase(Phase::Planning);
        const Proposal proposal = mission_.propose();
        const Decision decision = await_decision(proposal);
        flush_notes();
        if (decision.kind == Decision::Kind::Replan) continue;
        if (decision.kind == Decision::Kind::Stop) continue;  // the loop's top says why
        Outcome outcome = mission_.execute(decision.proposal);  // settled as Executing already
        outcome.overridden = decision.overridden;
        if (on_step) on_step(decision.proposal, outcome);
    }
    flush_notes();
    set_phase(Phase::Ended);
}

void OperatorLoop::settle(Phase next, const std::string& too_late) {
    phase_ = next;
    if (next == Phase::Executing) move_started_ = std::chrono::steady_clock::now();
    pending_.reset();
    for (Command& late : commands_) late.answer.set_value({409, too_late});
    commands_.clear();
    ++version_;
}

OperatorLoop::Decision OperatorLoop::await_decision(const Proposal& proposal) {
    {
        std::lock_guard lock(mutex_);
        phase_ = Phase::Waiting;
        pending_ = proposal;
    }
    publish();
    std::unique_lock lock(mutex_);
    for (;;) {
        if (stop_requested_ || shut_down_) break;
        if (!paused_ && options_.auto_approve) {
            settle(Phase::Executing, "approved by the station (--auto)");
            lock.unlock();
            publish();
            return {Decision::Kind::Execute, proposal, false};
        }
        if (commands_.empty()) {
            changed_.wait(lock, [&] { return !commands_.empty() || stop_requested_ || shut_down_ || (!paused_ && options_.auto_approve); });
            continue;
        }
        Command command = std::move(commands_.front());
        commands_.pop_front();
        lock.unlock();
        flush_notes();
        ActionResult answer;
        std::optional<Decision> decision = handle(command, proposal, answer);
        if (decision) {
            // The state says what was decided before the operator hears the answer; whatever
            // else was asked meanwhile came too late.
            {
                std::lock_guard relock(mutex_);
                settle(decision->kind == Decision::Kind::Execute ? Phase::Executing : Phase::Planning,
                       "the decision was taken already");
            }
            publish();
            command.answer.set_value(answer);
            return *decision;
        }
        publish();  // the log has the action
        command.answer.set_value(answer);
        lock.lock();
    }
    settle(Phase::Planning, "the mission is stopping");
    return {Decision::Kind::Stop, proposal, false};
}

std::optional<OperatorLoop::Decision> OperatorLoop::handle(const Command& command, const Proposal& proposal,
                                                           ActionResult& result) {
    const auto answer = [&](int status, const std::string& message) { result = {status, message}; };
    switch (command.kind) {
        case Command::Kind::Approve: {
            mission_.log_operator("approved " + describe(proposal));
            answer(200, "approved " + describe(proposal));
            return Decision{Decision::Kind::Execute, proposal, false};
        }
        case Command::Kind::Override: {
            std::string why;
            std::optional<Proposal> view = mission_.override_view(command.goal, why);
            if (!view) {
                mission_.log_operator("override to " + where(command.goal) + " refused: " + why);
                answer(422, "the view at " + where(command.goal) + " cannot be taken: " + why);
                return std::nullopt;
            }
            char length[32];
            std::snprintf(length, sizeof length, "%.2f m", view->path_length_m);
            const std::string text = "override: the view at " + where(command.goal) + " instead of " +
                                     describe(proposal) + ", a path of " + length;
            mission_.log_operator(text);
            answer(200, text);
            return Decision{Decision::Kind::Execute, *view, true};
        }
        case Command::Kind::Door: {
            if (proposal.kind != Proposal::Kind::CrossDoor) {
                answer(409, "no door transition is pending (the pending decision is " + describe(proposal) + ")");
                return std::nullopt;
            }
            if (command.door != proposal.door) {
                answer(409, "door " + std::to_string(command.door) + " is not the one proposed (door " +
                                std::to_string(proposal.door) + ")");
                return std::nullopt;
            }
            if (command.approve) {
                mission_.log_operator("approved " + describe(proposal));
                answer(200, "approved " + describe(proposal));
                return Decision{Decision::Kind::Execute, proposal, false};
            }
            std::string why;
            if (!mission_.refuse_door(proposal.door, why)) {
                answer(404, why);
                return std::nullopt;
            }
            answer(200, "door " + std::to_string(proposal.door) + " refused: it will not be crossed; planning again");
            return Decision{Decision::Kind::Replan, proposal, false};
        }
    }
    return std::nullopt;
}

ActionResult OperatorLoop::submit(Command command) {
    std::future<ActionResult> answer = command.answer.get_future();
    {
        std::lock_guard lock(mutex_);
        if (phase_ == Phase::Ended) return {409, "the mission has ended: " + snapshot_->state.value("end_reason", std::string())};
        if (phase_ != Phase::Waiting || !pending_) return {409, std::string("no decision is pending (") + phase_name() + ")"};
        if (paused_) return {409, "the station is paused: resume first"};
        if (stop_requested_) return {409, "the mission is stopping"};
        commands_.push_back(std::move(command));
    }
    changed_.notify_all();
    return answer.get();
}

ActionResult OperatorLoop::approve() { return submit({Command::Kind::Approve, {}, -1, true, {}}); }

ActionResult OperatorLoop::override_view(const Pose2& goal) { return submit({Command::Kind::Override, goal, -1, true, {}}); }

ActionResult OperatorLoop::decide_door(int door, bool approve) { return submit({Command::Kind::Door, {}, door, approve, {}}); }

ActionResult OperatorLoop::pause() {
    std::string message;
    {
        std::lock_guard lock(mutex_);
        if (phase_ == Phase::Ended) return {409, "the mission has ended"};
        if (paused_) return {409, "already paused"};
        paused_ = true;
        note("paused");
        message = phase_ == Phase::Executing ? "pausing after the current move" : "paused";
    }
    changed_.notify_all();
    return {200, message};
}

ActionResult OperatorLoop::resume() {
    {
        std::lock_guard lock(mutex_);
        if (phase_ == Phase::Ended) return {409, "the mission has ended"};
        if (!paused_) return {409, "not paused"};
        paused_ = false;
        note("resumed");
    }
    changed_.notify_all();
    return {200, "resumed"};
}

ActionResult OperatorLoop::stop() {
    std::string message;
    {
        std::lock_guard lock(mutex_);
        if (phase_ == Phase::Ended) return {409, "the mission has ended already"};
        if (stop_requested_) return {409, "the mission is stopping already"};
        stop_requested_ = true;
        note("stop");
        message = phase_ == Phase::Executing ? "stopping now: the scan or drive under way is cut short; the session is then written"
                                             : "stopping; the session is then written";
    }
    mission_.interrupt("stopped by the operator");  // cuts the device request under way short
    changed_.notify_all();
    return {200, message};
}

void OperatorLoop::shut_down() {
    {
        std::lock_guard lock(mutex_);
        shut_down_ = true;
        ++version_;
    }
    mission_.interrupt("the station was shut down");
    changed_.notify_all();
}

}  // namespace nbv::station
