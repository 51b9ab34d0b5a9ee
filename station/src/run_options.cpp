#include "run_options.hpp"

#include <cmath>
#include <filesystem>

#include "cli_support.hpp"
#include "json_numbers.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv::station {

using nlohmann::json;

nlohmann::json run_options_json(const RunOptions& o) {
    const WorldArguments& w = o.world;
    json world = {{"path", w.path.empty() ? "" : std::filesystem::absolute(w.path).string()},
                  {"up", w.up}, {"scale", w.scale}, {"add_floor", w.add_floor}};
    if (w.ceiling_m) world["ceiling_m"] = *w.ceiling_m;
    if (w.floor_z_m) world["floor_z_m"] = *w.floor_z_m;
    json out = {{"start", {{"x", o.start.x_m}, {"y", o.start.y_m}, {"yaw_deg", rad_to_deg(o.start.yaw_rad)}}},
            {"planner", o.planner},
            {"seed", o.seed},
            {"max_scans", o.max_scans},
            {"max_mission_time_min", o.max_mission_time_min},
            {"ring_images", o.ring_images},
            {"loop_closing", o.loop_closing}};
    if (o.on_devices()) {
        out["devices"] = {{"robot_file", std::filesystem::absolute(o.devices_robot_file).string()}};
    } else if (o.ros) {
        out["ros"] = {{"base", o.ros_robot.goals ? "goals" : "velocity"}, {"rosi_angle", o.ros_robot.angles_from_tf ? "tf" : "joint_states"}};
        if (!o.ros_robot.cloud_topic.empty()) out["ros"]["cloud"] = o.ros_robot.cloud_topic;
        if (!o.ros_robot.camera_raw_topic.empty()) out["ros"]["camera_raw"] = o.ros_robot.camera_raw_topic;
    } else {
        out["world"] = world;
    }
    return out;
}

namespace {

RunOptions run_options_from(const json& j) {
    RunOptions o;
    if (j.contains("devices")) {
        o.devices_robot_file = j.at("devices").at("robot_file").get<std::string>();
        if (o.devices_robot_file.empty()) throw std::invalid_argument("\"robot_file\" must name the robot file");
    }
    o.ros = j.contains("ros") && !o.on_devices();
    if (o.ros) {
        const std::string base = j.at("ros").value("base", "velocity");
        if (base != "velocity" && base != "goals") throw std::invalid_argument("\"base\" must be velocity or goals");
        o.ros_robot.goals = base == "goals";
        const std::string angle = j.at("ros").value("rosi_angle", "joint_states");
        if (angle != "joint_states" && angle != "tf") throw std::invalid_argument("\"rosi_angle\" must be joint_states or tf");
        o.ros_robot.angles_from_tf = angle == "tf";
        o.ros_robot.cloud_topic = j.at("ros").value("cloud", "");
        o.ros_robot.camera_raw_topic = j.at("ros").value("camera_raw", "");
    }
    const json& w = o.on_robot() ? json{{"path", ""}, {"up", "y"}, {"scale", 1.0}, {"add_floor", false}} : j.at("world");
    o.world.path = w.at("path").get<std::string>();
    o.world.up = w.at("up").get<std::string>();
    o.world.scale = w.at("scale").get<double>();
    o.world.add_floor = w.at("add_floor").get<bool>();
    if (w.contains("ceiling_m")) o.world.ceiling_m = w["ceiling_m"].get<double>();
    if (w.contains("floor_z_m")) o.world.floor_z_m = w["floor_z_m"].get<double>();
    const json& s = j.at("start");
    o.start = {s.at("x").get<double>(), s.at("y").get<double>(), deg_to_rad(s.at("yaw_deg").get<double>())};
    o.planner = j.at("planner").get<std::string>();
    if (o.planner != "nbv" && o.planner != "frontier") throw std::invalid_argument("unknown planner '" + o.planner + "'");
    o.seed = json_integer<std::uint64_t>(j.at("seed"));
    o.max_scans = json_int(j.at("max_scans"));
    o.max_mission_time_min = j.at("max_mission_time_min").get<double>();
    o.ring_images = json_int(j.at("ring_images"));
    o.loop_closing = j.at("loop_closing").get<std::string>();
    // What the command line would have refused (explore's checks).
    if (o.world.up != "y" && o.world.up != "z") throw std::invalid_argument("\"up\" must be y or z");
    if (!(o.world.scale > 0) || !std::isfinite(o.world.scale)) throw std::invalid_argument("\"scale\" must be > 0");
    if (o.world.ceiling_m && !(*o.world.ceiling_m > 0 && std::isfinite(*o.world.ceiling_m))) {
        throw std::invalid_argument("\"ceiling_m\" must be > 0");
    }
    if (o.world.floor_z_m && !std::isfinite(*o.world.floor_z_m)) throw std::invalid_argument("\"floor_z_m\" must be finite");
    if (!o.start.translation().allFinite() || !std::isfinite(o.start.yaw_rad)) throw std::invalid_argument("\"start\" must be finite");
    if (o.max_scans < 0 || o.max_scans > kMaxScansLimit) {
        throw std::invalid_argument("\"max_scans\" must be 0 to " + std::to_string(kMaxScansLimit));
    }
    if (!(o.max_mission_time_min > 0) || !std::isfinite(o.max_mission_time_min)) {
        throw std::invalid_argument("\"max_mission_time_min\" must be > 0");
    }
    if (o.ring_images < kMinRingImages || o.ring_images > kMaxRingImages) {
        throw std::invalid_argument("\"ring_images\" must be " + std::to_string(kMinRingImages) + " to " +
                                    std::to_string(kMaxRingImages));
    }
    if (o.loop_closing != "slerp" && o.loop_closing != "pose-graph") {
        throw std::invalid_argument("\"loop_closing\" must be slerp or pose-graph");
    }
    return o;
}

}  // namespace

RunOptions run_options_from_begin_record(const std::string& record, const std::string& file) {
    try {
        const json begin = json::parse(record);
        if (!begin.is_object() || begin.value("kind", json()) != "begin" ||
            begin.value("format", json()) != "nbv-session-journal" || begin.value("version", json()) != 1) {
            throw std::invalid_argument("the first record is no nbv-session-journal begin record, version 1");
        }
        return run_options_from(begin.at("options"));
    } catch (const std::exception& e) {
        throw InputError(file + ": " + e.what());
    }
}

}  // namespace nbv::station
