#include "commands/explore_resume.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "checkpoint_json.hpp"
#include "cli_support.hpp"
#include "json_numbers.hpp"
#include "nbv/drivers/io/journal_files.hpp"
#include "nbv/drivers/io/recorded_scans.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/engine/math/angles.hpp"
#include "session_dir.hpp"

namespace nbv::station {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// The begin record's options (the journal's first record).
RunOptions read_options(const fs::path& journal) {
    drivers::JournalLines lines;
    try {
        lines = drivers::read_journal(journal);
    } catch (const drivers::FileError& e) {
        throw InputError(std::string("nothing to resume: ") + e.what());
    }
    if (lines.records.empty()) throw InputError(journal.string() + ": no begin record");
    return run_options_from_begin_record(lines.records.front(), journal.string());
}

/// A session that ended Stopped or DeviceFault (its summary says so) goes back to being
/// unfinished: moved to `partial`, to be resumed. False where it is no such session.
bool reopen_stopped(const fs::path& session, const fs::path& partial) {
    std::optional<std::string> text;
    try {
        if (!fs::exists(session / "resume.json")) return false;
        text = drivers::read_optional_file(session / "summary.json");
    } catch (const drivers::FileError&) {
        return false;
    }
    if (!text) return false;
    const json summary = json::parse(*text, nullptr, false);
    const std::string end = summary.is_object() ? summary.value("end", "") : "";
    if (end != "stopped" && end != "device_fault") return false;
    std::error_code ec;
    fs::rename(session, partial, ec);
    if (ec) throw InputError("cannot reopen '" + session.string() + "' to resume it: " + ec.message());
    return true;
}

/// resume.json's simulator state: where the simulated robot truly stood, its counters, the
/// truth so far.
void read_simulator_state(const json& j, const fs::path& file, ResumePoint& r) {
    try {
        const json& sim = j.at("simulator");
        const json& p = sim.at("true_pose");
        r.true_pose = {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
        const json& c = sim.at("counters");
        r.counters = {c.at("clock_s").get<double>(), json_integer<std::uint64_t>(c.at("images")),
                      json_integer<std::uint64_t>(c.at("frames")), json_integer<std::uint64_t>(c.at("motions"))};
        r.truth = sim.at("truth");
        if (!r.truth.is_array()) throw std::invalid_argument("\"truth\" must be a list");
    } catch (const std::exception& e) {
        throw InputError(file.string() + ": no simulator state (" + e.what() + ")");
    }
}

/// resume.json's device state: the base's last report, where it had given one.
void read_device_state(const json& j, const fs::path& file, ResumePoint& r) {
    try {
        const json& base = j.at("devices").value("base", json());
        if (base.is_null()) return;
        r.base_reading = drivers::BaseReading{
            {base.at("x").get<double>(), base.at("y").get<double>(), base.at("yaw_rad").get<double>()},
            base.at("clock_s").get<double>()};
        if (!r.base_reading->pose.translation().allFinite() || !std::isfinite(r.base_reading->pose.yaw_rad) ||
            !std::isfinite(r.base_reading->clock_s)) {
            throw std::invalid_argument("the base's reading must be finite");
        }
    } catch (const std::exception& e) {
        throw InputError(file.string() + ": no device state (" + e.what() + ")");
    }
}

/// resume.json's ROS state: the robot's odometry pose, where it had reported one.
void read_ros_state(const json& j, const fs::path& file, ResumePoint& r) {
    try {
        const json& odom = j.at("ros").value("odom", json());
        if (odom.is_null()) return;
        r.ros_odometry = Pose2{odom.at("x").get<double>(), odom.at("y").get<double>(), odom.at("yaw_rad").get<double>()};
        if (!r.ros_odometry->translation().allFinite() || !std::isfinite(r.ros_odometry->yaw_rad)) {
            throw std::invalid_argument("the odometry must be finite");
        }
    } catch (const std::exception& e) {
        throw InputError(file.string() + ": no ROS state (" + e.what() + ")");
    }
}

}  // namespace

SurfelCloud read_image_cloud(const fs::path& ply) {
    try {
        drivers::RecordedScan scan = drivers::read_ply(ply);
        const std::size_t n = scan.points.size();
        if (scan.normals.size() != n || scan.remission.size() != n || scan.colors.size() != n) {
            throw InputError(ply.string() + " lacks the normals, intensity or colours an image has");
        }
        ScanMesh mesh;
        mesh.vertices = std::move(scan.points);
        mesh.normals = std::move(scan.normals);
        mesh.remission = std::move(scan.remission);
        mesh.colors = std::move(scan.colors);
        return surfels_from_mesh(mesh);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

std::optional<nlohmann::json> read_checkpoint_file(const fs::path& file) {
    std::optional<std::string> text;
    try {
        text = drivers::read_optional_file(file);
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    if (!text) return std::nullopt;
    json j = json::parse(*text, nullptr, false);
    if (!j.is_object() || j.value("format", "") != "nbv-session-checkpoint" || j.value("version", 0) != 1) {
        throw InputError(file.string() + ": not an nbv-session-checkpoint, version 1");
    }
    return j;
}

ResumePoint read_resume_point(const fs::path& session) {
    ResumePoint r;
    r.partial = partial_of(session);
    std::error_code ec;
    if (!fs::exists(r.partial, ec) && reopen_stopped(session, r.partial)) {
        spdlog::info("'{}' was stopped (by the operator, a signal or a device): going on with it", session.string());
    }
    if (!fs::is_directory(r.partial, ec)) {
        throw InputError("nothing to resume: '" + r.partial.string() + "' does not exist (is '" + session.string() +
                         "' a finished session, or one never begun?)");
    }
    r.options = read_options(r.partial / "journal.jsonl");
    try {
        r.robot = drivers::read_robot_file(r.partial / "robot.yaml");
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    const fs::path file = r.partial / "resume.json";
    std::optional<json> j;
    try {
        j = read_checkpoint_file(file);
    } catch (const InputError& e) {
        throw InputError(std::string("nothing to resume: ") + e.what());
    }
    if (!j) throw InputError("nothing to resume: '" + file.string() + "' is missing (killed before its first image?)");
    r.checkpoint = checkpoint_from_json(j->at("mission"), file);
    if (r.options.on_devices()) {
        read_device_state(*j, file, r);
    } else if (r.options.ros) {
        read_ros_state(*j, file, r);
    } else {
        read_simulator_state(*j, file, r);
    }
    for (const MappedScanRecord& image : r.checkpoint.images) {
        try {
            r.clouds.push_back(read_image_cloud(r.partial / "images" / (image.name + ".ply")));
        } catch (const InputError& e) {
            throw InputError(std::string("cannot resume: ") + e.what());
        }
    }
    try {
        if (const std::optional<std::string> summary = drivers::read_optional_file(r.partial / "summary.json")) {
            const json s = json::parse(*summary, nullptr, false);
            if (s.is_object() && s.contains("compute_time_s") && s["compute_time_s"].is_number()) {
                r.compute_time_s = s["compute_time_s"].get<double>();
            }
        }
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
    spdlog::info("resuming '{}' from its checkpoint: {} images, {:.1f} min of mission time", r.partial.string(),
                 r.checkpoint.images.size(), r.checkpoint.mission_time_s / 60.0);
    return r;
}

nlohmann::json simulator_json(const drivers::SimulatedRobot& sim) {
    const Pose2 t = sim.true_pose();
    const drivers::SimulationCounters c = sim.counters();
    return {{"true_pose", json::array({t.x_m, t.y_m, t.yaw_rad})},
            {"counters", {{"clock_s", c.clock_s}, {"images", c.images}, {"frames", c.frames}, {"motions", c.motions}}}};
}

}  // namespace nbv::station
