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

std::shared_ptr<drivers::RecordedScan> as_recorded(const std::string& name, const ScanMesh& mesh) {
    auto scan = std::make_shared<drivers::RecordedScan>();
    scan->name = name;
    scan->points = mesh.vertices;
    scan->colors = mesh.colors;
    scan->remission = mesh.remission;
    scan->triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        scan->triangles.emplace_back(static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2]));
    }
    return scan;
}

// The paths the robot was sent along (each proposal's waypoints) and whether it got there.
std::vector<DrivenPath> driven_paths(const std::vector<LogEntry>& log) {
    std::vector<DrivenPath> paths;
    for (std::size_t k = 0; k < log.size(); ++k) {
        if (log[k].event != MissionEvent::Proposal || log[k].waypoints.size() < 2) continue;
        DrivenPath path{log[k].waypoints, false};
        bool executed = false;
        for (std::size_t n = k + 1; n < log.size() && log[n].event != MissionEvent::Proposal; ++n) {
            if (log[n].event != MissionEvent::Outcome) continue;
            executed = true;
            path.completed = log[n].completed;
            break;
        }
        if (executed) paths.push_back(std::move(path));
    }
    return paths;
}

// Whether the 3D view of b would draw the same as a's.
bool same_model(const StationSnapshot& a, const StationSnapshot& b) {
    if (a.images.size() != b.images.size() || a.doors.size() != b.doors.size() || a.paths.size() != b.paths.size()) {
        return false;
    }
    if (!a.robot.translation().isApprox(b.robot.translation(), 1e-9) || std::abs(a.robot.yaw_rad - b.robot.yaw_rad) > 1e-9) {
        return false;
    }
    for (std::size_t i = 0; i < a.images.size(); ++i) {
        if (a.images[i].scan != b.images[i].scan || !a.images[i].T_map_scan.isApprox(b.images[i].T_map_scan, 1e-12)) return false;
    }
    for (std::size_t d = 0; d < a.doors.size(); ++d) {
        if (a.doors[d].used != b.doors[d].used || a.doors[d].refused != b.doors[d].refused ||
            !a.doors[d].position.isApprox(b.doors[d].position, 1e-9)) {
            return false;
        }
    }
    return true;
}

}  // namespace

OperatorLoop::OperatorLoop(Mission& mission, OperatorLoopOptions options) : mission_(mission), options_(options) {
    publish();
}

void OperatorLoop::add_image(const TakenImage& image) {
    if (static_cast<int>(images_.size()) <= image.index) images_.resize(image.index + 1);
    images_[image.index] = as_recorded(image.name, image.scan->mesh);
}

void OperatorLoop::publish() {
    auto s = std::make_shared<StationSnapshot>();
    const ScanMap& map = mission_.map();
    for (std::size_t i = 0; i < map.size() && i < images_.size(); ++i) {
        const MappedScan& m = map.scan(static_cast<int>(i));
        if (images_[i]) s->images.push_back({m.name, m.T_map_scan, m.registered || i == 0, images_[i]});
    }
    s->grid = mission_.grid();
    s->robot = mission_.pose();
    const ExplorationPlanner& planner = mission_.planner();
    for (const Door& door : planner.doors().doors()) {
        s->doors.push_back({door.center, door.crossing_yaw_rad, door.width_m, door.used, door.refused});
    }
    s->paths = driven_paths(mission_.log());
    json rooms = json::array();
    for (const Space& space : planner.spaces()) {
        rooms.push_back({{"kind", to_string(space.kind)}, {"ring_center", {space.ring_center.x(), space.ring_center.y()}},
                         {"images", space.images.size()}, {"done", space.done}});
    }
    const auto& entries = mission_.log();
    json log = json::array();
    for (std::size_t k = entries.size() > options_.log_tail ? entries.size() - options_.log_tail : 0; k < entries.size(); ++k) {
        json e = to_json(entries[k]);
        e["index"] = k;
        e.erase("waypoints");
        log.push_back(std::move(e));
    }
    int registered = 0;
    for (std::size_t i = 0; i < map.size(); ++i) registered += map.scan(static_cast<int>(i)).registered;
    s->state = {{"station", "live"},
                {"planner", planner.name()},
                {"mode", to_string(planner.mode())},
                {"scans", map.size()},
                {"registered_scans", registered},
                {"max_scans", mission_.max_scans()},
                {"mission_time_s", mission_.mission_time_s()},
                {"path_length_m", mission_.path_length_m()},
                {"refused_motions", mission_.refused_motions()},
                {"robot", {{"x", s->robot.x_m}, {"y", s->robot.y_m}, {"yaw_deg", rad_to_deg(s->robot.yaw_rad)}}},
                {"doors", doors_json(s->doors)},
                {"rooms", rooms},
                {"finished", mission_.finished() && planner.mode() == ExplorationMode::Finished},
                {"end_reason", mission_.end_reason()},
                {"end", to_string(mission_.end())},
                {"log", log},
                {"log_size", entries.size()},
                {"paths", paths_json(s->paths)},
                {"rating_weights", rating_weights_json(to_string(planner.mode()))},
                {"grid", grid_geometry_json(s->grid)},
                {"legend", grid_legend_json()}};
    {
        std::lock_guard lock(mutex_);
        s->version = ++version_;
        s->model_version = snapshot_ && same_model(*snapshot_, *s) ? snapshot_->model_version : s->version;
        snapshot_ = std::move(s);
    }
    changed_.notify_all();
}

std::shared_ptr<const StationSnapshot> OperatorLoop::snapshot() const {
    std::lock_guard lock(mutex_);
    return snapshot_;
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
