// `station explore --devices`: a mission on the robot file's devices, here the simulated ones on
// pseudo-terminals (the RoSi's LMS200 and rotation unit, a base speaking docs/BASE_PROTOCOL.md)
// with a simulated robot in a world behind them, which the station never sees. The session holds
// no truth; its poses are checked against the robot's true poses here. Killed, it resumes with
// the motion its base counted after the checkpoint, supervised on the web station.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "nbv/drivers/io/robot_files.hpp"
#include "nbv/drivers/sim/simulated_line_base.hpp"
#include "nbv/drivers/sim/simulated_robot.hpp"
#include "nbv/engine/exploration/localizer.hpp"
#include "pty_rosi.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::station;
using file_clock = fs::file_time_type::clock;

/// The simulated robot's base behind the serial base, keeping the robot's true pose after each
/// motion (with when it ended) for the test, and the pose for the RoSi's lines, under one lock.
class WatchedBase final : public MobileBase {
public:
    explicit WatchedBase(drivers::SimulatedRobot& sim) : sim_(sim) { poses_.push_back({file_clock::time_point::min(), sim.true_pose()}); }
    MotionResult rotate(double angle_rad) override { return record(sim_.base().rotate(angle_rad)); }
    MotionResult translate(double distance_m) override { return record(sim_.base().translate(distance_m)); }
    Pose2 odometry() const override {
        const std::lock_guard<std::mutex> lock(mutex_);
        return sim_.base().odometry();
    }
    double time_s() const override {
        const std::lock_guard<std::mutex> lock(mutex_);
        return sim_.base().time_s();
    }
    void interrupt() override { sim_.base().interrupt(); }
    Pose2 true_pose() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return sim_.true_pose();
    }
    /// Where the robot truly stood at `t` (after the last motion that ended before it).
    Pose2 true_pose_at(file_clock::time_point t) const {
        const std::lock_guard<std::mutex> lock(mutex_);
        Pose2 at = poses_.front().second;
        for (const auto& [ended, pose] : poses_) {
            if (ended < t) at = pose;
        }
        return at;
    }

private:
    MotionResult record(MotionResult r) {
        const std::lock_guard<std::mutex> lock(mutex_);
        poses_.push_back({file_clock::now(), sim_.true_pose()});
        return r;
    }
    drivers::SimulatedRobot& sim_;
    mutable std::mutex mutex_;
    std::vector<std::pair<file_clock::time_point, Pose2>> poses_;
};

/// The simulated robot in the two-room world, its devices on ptys.
struct PtyRobot {
    explicit PtyRobot(const Pose2& start)
        : robot(drivers::read_robot_file(std::string(NBV_ASSETS_DIR_FOR_TESTS) + "/robots/research-0.55m.yaml")),
          sim(world, start, robot, drivers::simulation_for(robot, 3)),
          base(sim),
          line(base),
          rosi(world, scanner_in_world(start), RosiMount{}, 100, [] {
              drivers::SimRotationUnitConfig c;
              c.turn_period_s = 4.8;  // 1 deg lines at 75 Hz: one per degree of turn
              return c;
          }()) {
        rosi.follow = [this] { return scanner_in_world(base.true_pose()); };
    }
    Eigen::Isometry3d scanner_in_world(const Pose2& p) const { return p.to_isometry(world.floor_z()) * robot.T_robot_scanner; }

    /// The research robot's file with the devices' sections.
    fs::path robot_file(const fs::path& dir) const {
        const fs::path path = dir / "robot.yaml";
        std::ofstream(path) << testing::read_file(std::string(NBV_ASSETS_DIR_FOR_TESTS) + "/robots/research-0.55m.yaml")
                            << "rosi:\n  lms:\n    port: \"" << rosi.lms->line_path()
                            << "\"\n    baud: 500000\n    resolution_deg: 1\n  unit:\n    port: \"" << rosi.unit.line_path()
                            << "\"\n    kind: encoder\n  beta_step_deg: 1\n"
                               "base_device:\n  port: \"" << line.line_path() << "\"\n";
        return path;
    }

    drivers::WorldMesh world = testing::two_rooms_with_door();
    RobotDescription robot;
    drivers::SimulatedRobot sim;
    WatchedBase base;
    drivers::SimulatedLineBase line;
    testing::PtyRosi rosi;
};

std::vector<nlohmann::json> session_scans(const fs::path& session) {
    const nlohmann::json poses = nlohmann::json::parse(std::ifstream(session / "poses.json"));
    return poses["scans"].get<std::vector<nlohmann::json>>();
}

Eigen::Isometry3d matrix(const nlohmann::json& m) {
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = m.at(i).get<double>();
    return Eigen::Isometry3d(T);
}

TEST(StationDevices, ExploresOnTheDevicesWithoutTruthAndResumesWithTheMotionItsBaseCounted) {
    const fs::path dir = testing::temp_dir("explore-devices");
    const Pose2 start{2.0, 2.0, 0.0};
    PtyRobot devices(start);
    const fs::path robot = devices.robot_file(dir), session = dir / "session";

    // Killed after its third image; meanwhile the operator pushes the robot 0.3 m on and turns
    // it 10 deg, which its base counts.
    const fs::path third = session.string() + ".partial/images/scan002.ply";
    ASSERT_TRUE(testing::spawn_and_kill_when({"explore", "--devices", "--robot", robot.string(), "--start", "2,2,0",
                                              "--max-scans", "5", "--out", session.string()},
                                             [&] { return fs::exists(third); }, 200, 300));
    ASSERT_TRUE(devices.base.rotate(deg_to_rad(10.0)).completed);
    ASSERT_TRUE(devices.base.translate(0.3).completed);
    // Resumed under the web station (approving every proposal itself).
    const CliRun resumed = station("explore --resume " + session.string() + " --web 127.0.0.1:0 --auto --exit-when-done");
    ASSERT_EQ(resumed.exit_code, 3) << resumed.output;  // the image limit
    EXPECT_NE(resumed.output.find("stopped after 5 images"), std::string::npos) << resumed.output;
    EXPECT_NE(resumed.output.find("after the checkpoint"), std::string::npos) << resumed.output;
    EXPECT_NE(resumed.output.find("web station: http://127.0.0.1:"), std::string::npos) << resumed.output;

    // No truth in the session: the station never saw it.
    EXPECT_FALSE(fs::exists(session / "truth.json"));
    const nlohmann::json checkpoint = nlohmann::json::parse(std::ifstream(session / "resume.json"));
    EXPECT_FALSE(checkpoint.contains("simulator"));
    EXPECT_TRUE(checkpoint["devices"].contains("base")) << checkpoint["devices"].dump();
    std::ifstream journal(session / "journal.jsonl");
    std::string begin;
    std::getline(journal, begin);
    EXPECT_EQ(nlohmann::json::parse(begin)["options"]["devices"]["robot_file"], fs::absolute(robot).string());

    // Every image registered, where the robot truly stood (the world's frame is the map's: the
    // start was given as the true one).
    const std::vector<nlohmann::json> scans = session_scans(session);
    ASSERT_EQ(scans.size(), 5u);
    double worst_m = 0.0, worst_deg = 0.0;
    for (const nlohmann::json& s : scans) {
        const std::string name = s["name"];
        EXPECT_TRUE(s["registered"].get<bool>()) << name << ": " << s.value("failure", "");
        const Pose2 estimate = robot_pose_from_scan(matrix(s["T_map_scan"]), devices.robot);
        const Pose2 truth = devices.base.true_pose_at(fs::last_write_time(session / "images" / (name + ".ply")));
        worst_m = std::max(worst_m, (estimate.translation() - truth.translation()).norm());
        worst_deg = std::max(worst_deg, std::abs(rad_to_deg(wrap_angle(estimate.yaw_rad - truth.yaw_rad))));
    }
    std::printf("explored on the ptys' devices: 5 images, worst pose error %.1f cm / %.2f deg\n", 100 * worst_m, worst_deg);
    EXPECT_LT(worst_m, 0.05);
    EXPECT_LT(worst_deg, 1.0);
}

TEST(StationDevices, MissingDeviceSectionsAndWorldOptionsAreRefusedByName) {
    const fs::path dir = testing::temp_dir("explore-devices-bad");
    const std::string builtin = std::string(NBV_ASSETS_DIR_FOR_TESTS) + "/robots/research-0.55m.yaml";
    CliRun r = station("explore --devices --out " + (dir / "a").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--devices needs --robot"), std::string::npos) << r.output;
    r = station("explore --devices --robot " + builtin + " --out " + (dir / "b").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("no rosi: section"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "b.partial"));  // nothing begun is left behind
    r = station("explore --devices --robot " + builtin + " --world x.obj --out " + (dir / "c").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("--world cannot be given with it"), std::string::npos) << r.output;

    const fs::path file = dir / "robot.yaml";
    std::ofstream(file) << "rosi:\n  lms:\n    port: /dev/nbv-no-such-port\n  unit:\n    port: /dev/nbv-no-such-unit\n";
    r = station("explore --devices --robot " + file.string() + " --out " + (dir / "d").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("no base_device: section"), std::string::npos) << r.output;
    std::ofstream(file, std::ios::app) << "base_device:\n  port: /dev/nbv-no-such-base\n  baud: 14400\n";
    r = station("explore --devices --robot " + file.string() + " --out " + (dir / "d").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("'base_device.baud' must be 9600"), std::string::npos) << r.output;
    std::ofstream(file) << "rosi:\n  lms:\n    port: /dev/nbv-no-such-port\n  unit:\n    port: /dev/nbv-no-such-unit\n"
                           "base_device:\n  port: /dev/nbv-no-such-base\n";
    r = station("explore --devices --robot " + file.string() + " --out " + (dir / "d").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("/dev/nbv-no-such-port"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "d.partial"));
}

}  // namespace
}  // namespace nbv
