#include "live_session.hpp"

#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "checkpoint_json.hpp"
#include "cli_support.hpp"
#include "nbv/drivers/io/grid_files.hpp"
#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/io/scan_files.hpp"
#include "nbv/drivers/io/session_files.hpp"
#include "nbv/engine/math/angles.hpp"

namespace nbv::station {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Seconds of wall time spent in `work`, added to `total`; FileErrors become InputErrors.
template <typename Work>
auto timed(double& total, Work&& work) {
    const auto begin = std::chrono::steady_clock::now();
    struct Add {
        double& total;
        std::chrono::steady_clock::time_point begin;
        ~Add() { total += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count(); }
    } add{total, begin};
    try {
        return work();
    } catch (const drivers::FileError& e) {
        throw InputError(std::string("the session: ") + e.what());
    }
}

json matrix_json(const Eigen::Isometry3d& T) {
    json m = json::array();
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m.push_back(T.matrix()(r, c));
    }
    return m;
}

drivers::JournalWriter open_journal(const fs::path& folder) {
    try {
        return drivers::JournalWriter(folder / "journal.jsonl");
    } catch (const drivers::FileError& e) {
        throw InputError(e.what());
    }
}

}  // namespace

LiveSession::LiveSession(fs::path folder, const json& options, const RobotDescription& robot)
    : folder_(std::move(folder)), journal_(open_journal(folder_)) {
    timed(write_s_, [&] {
        drivers::write_file_atomically(folder_ / "robot.yaml", drivers::robot_file_text(robot));
        journal_.append(json{{"kind", "begin"}, {"format", "nbv-session-journal"}, {"version", 1}, {"options", options}}.dump());
        drivers::sync_folder(folder_);
    });
}

LiveSession::LiveSession(fs::path folder, json truth, std::size_t images)
    : folder_(std::move(folder)), journal_(open_journal(folder_)), truth_(std::move(truth)) {
    timed(write_s_, [&] {
        for (const std::string& line : drivers::read_journal(journal_.path()).records) {
            const json record = json::parse(line, nullptr, false);
            logged_ += record.is_object() && record.value("kind", "") == "log";
        }
        append({{"kind", "resume"}, {"images", images}});
    });
}

void LiveSession::write_checkpoint(const Mission& mission, const json& robot_state) {
    const MissionCheckpoint checkpoint = mission.checkpoint();
    json mission_json = checkpoint_json(checkpoint);
    if (!planner_.is_null()) mission_json["planner"] = planner_;
    json file = {{"format", "nbv-session-checkpoint"}, {"version", 1}, {"mission", mission_json}};
    file.update(robot_state);  // "simulator" or "devices"
    if (file.contains("simulator")) file["simulator"]["truth"] = truth_;
    drivers::write_file_atomically(folder_ / "resume.json", file.dump(-1, ' ', false, json::error_handler_t::replace));
}

void LiveSession::append(const json& record) {
    journal_.append(record.dump(-1, ' ', false, json::error_handler_t::replace));
}

void LiveSession::write_poses(const Mission& mission) {
    std::vector<drivers::SessionPose> poses;
    for (std::size_t i = 0; i < mission.map().size(); ++i) {
        const MappedScan& s = mission.map().scan(static_cast<int>(i));
        poses.push_back({s.name, s.T_map_scan, s.registered || i == 0, s.failure});
    }
    drivers::write_poses_json(folder_ / "poses.json", poses);
}

namespace {

/// The camera's picture beside its image (JPEG, quality 95: for `station calibrate --session` and
/// textures), written atomically.
void write_picture(const fs::path& file, const RgbImage& picture) {
    cv::Mat rgb(picture.height, picture.width, CV_8UC3, const_cast<std::uint8_t*>(picture.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
    drivers::write_file_atomically(file, std::string(jpeg.begin(), jpeg.end()));
}

}  // namespace

void LiveSession::add_image(const Mission& mission, const TakenImage& image, const std::optional<Pose2>& truth,
                            const json& robot_state) {
    timed(write_s_, [&] {
        drivers::write_scan(folder_ / "images" / (image.name + ".ply"), image.scan->mesh, Eigen::Isometry3d::Identity());
        if (image.picture && !image.picture->empty()) write_picture(folder_ / "images" / (image.name + ".jpg"), *image.picture);
        const MappedScan& s = mission.map().scan(image.index);
        json record = {{"kind", "image"}, {"index", image.index}, {"name", image.name}, {"t_s", mission.mission_time_s()},
                       {"registered", s.registered || image.index == 0}, {"T_map_scan", matrix_json(s.T_map_scan)}};
        if (truth) {
            record["truth"] = {{"x", truth->x_m}, {"y", truth->y_m}, {"yaw_deg", rad_to_deg(truth->yaw_rad)}};
            truth_.push_back({{"name", image.name}, {"x", truth->x_m}, {"y", truth->y_m}, {"yaw_deg", record["truth"]["yaw_deg"]}});
        }
        write_checkpoint(mission, robot_state);  // the image is the session's from here on
        append(record);
        write_poses(mission);
        if (!truth) return;
        drivers::write_file_atomically(folder_ / "truth.json",
                                       json{{"format", "nbv-simulator-truth"}, {"version", 1},
                                            {"note", "true robot poses at each image; for evaluation only"},
                                            {"images", truth_}}.dump(2) + "\n");
    });
}

json LiveSession::write_state(const Mission& mission, const RunFacts& facts) {
    for (; logged_ < mission.log().size(); ++logged_) append({{"kind", "log"}, {"entry", to_json(mission.log()[logged_])}});
    write_poses(mission);
    drivers::write_grid_map(folder_, mission.grid());
    json summary = exploration_summary(mission, facts);
    drivers::write_file_atomically(folder_ / "summary.json", summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    return summary;
}

void LiveSession::step(const Mission& mission, const RunFacts& facts, const json& robot_state) {
    timed(write_s_, [&] {
        planner_ = planner_json(mission.planner().checkpoint());
        write_checkpoint(mission, robot_state);
        write_state(mission, facts);
        append({{"kind", "step"}, {"t_s", mission.mission_time_s()}, {"images", mission.map().size()},
                {"path_length_m", mission.path_length_m()}});
    });
}

json LiveSession::finish(const Mission& mission, const RunFacts& facts) {
    return timed(write_s_, [&] {
        json summary = write_state(mission, facts);
        std::vector<unsigned char> png;
        cv::imencode(".png", drivers::grid_attribute_image(mission.grid(), 2), png);
        drivers::write_file_atomically(folder_ / "grid_attributes.png", std::string(png.begin(), png.end()));
        append({{"kind", "end"}, {"t_s", mission.mission_time_s()}, {"end", to_string(mission.end())}});
        return summary;
    });
}

}  // namespace nbv::station
