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
        r.true_pose = pose2_from_json(sim.at("true_pose"));
        const json& c = sim.at("counters");
        r.counters = {c.at("clock_s").get<double>(), json_integer<std::uint64_t>(c.at("images")),
                      json_integer<std::uint64_t>(c.at("frames")), json_integer<std::uint64_t>(c.at("motions"))};
        r.truth = sim.at("truth");
        if (!r.truth.is_array()) throw std::invalid_argument("\"truth\" must be a list");
    } catch (const std::exception& e) {
        throw InputError(file.string() + ": no simulator state (" + e.what() + ")");
    }
}

/// A robot's odometry pose as resume.json keeps it ([x, y, yaw]), finite.
Pose2 odometry_pose(const json& j) {
    const Pose2 p = pose2_from_json(j);
    if (!p.translation().allFinite() || !std::isfinite(p.yaw_rad)) throw std::invalid_argument("the odometry must be finite");
    return p;
}

/// resume.json's state of a real robot: its odometry's last report where it had given one, on
/// the serial devices with the base's clock ("devices": {"base": {"pose", "clock_s"}}), on ROS
/// alone ("ros": {"odom"}).
void read_robot_state(const json& j, const fs::path& file, ResumePoint& r) {
    const bool devices = r.options.on_devices();
    try {
        const json& report = devices ? j.at("devices").value("base", json()) : j.at("ros").value("odom", json());
        if (report.is_null()) return;
        if (devices) {
            r.base_reading = drivers::BaseReading{odometry_pose(report.at("pose")), report.at("clock_s").get<double>()};
            if (!std::isfinite(r.base_reading->clock_s)) throw std::invalid_argument("the base's clock must be finite");
        } else {
            r.ros_odometry = odometry_pose(report);
        }
    } catch (const std::exception& e) {
        throw InputError(file.string() + ": no " + (devices ? "device" : "ROS") + " state (" + e.what() + ")");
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
    if (r.options.on_robot()) {
        read_robot_state(*j, file, r);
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
    return {{"true_pose", pose2_json(t)},
            {"counters", {{"clock_s", c.clock_s}, {"images", c.images}, {"frames", c.frames}, {"motions", c.motions}}}};
}

}  // namespace nbv::station
