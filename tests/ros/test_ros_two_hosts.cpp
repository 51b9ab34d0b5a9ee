// The robot and the station on two hosts: as root, the test makes two network namespaces joined
// by a veth pair (addresses of its own, 10.213.N.1 and .2), runs the master and
// `station sim-robot --ros` in the first and `station explore --ros` in the second, so that the
// master's XML-RPC, every topic and the web station's page (fetched from the robot's side) cross
// a real network link (ROS_IP on each side). Skipped,
// saying why, where namespaces cannot be made (not root, no `ip`).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ros_master.hpp"
#include "station_runner.hpp"
#include "test_worlds.hpp"
// After Eigen: <resolv.h>, which httplib brings in, defines a macro _res that Eigen's names clash with.
#include <fcntl.h>
#include <httplib.h>
#include <sched.h>
#include <unistd.h>

namespace nbv {
namespace {

namespace fs = std::filesystem;

/// `command` through the shell (the namespaces' set-up); its exit status and output.
testing::CliRun shell(const std::string& command) {
    testing::CliRun run;
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) run.output += buffer.data();
    const int status = ::pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

/// GET `path` from host:port as seen from namespace `ns` (this thread alone enters it), tried until
/// it answers 200 or `wait_s` passes; the last status (-1: no answer).
int get_from(const std::string& ns, const std::string& host, int port, const std::string& path, double wait_s) {
    int status = -1;
    std::thread t([&] {
        const int fd = ::open(("/var/run/netns/" + ns).c_str(), O_RDONLY);
        if (fd < 0) return;
        const bool entered = ::setns(fd, CLONE_NEWNET) == 0;
        ::close(fd);
        if (!entered) return;
        httplib::Client client(host, port);
        client.set_connection_timeout(1, 0);
        for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
             std::chrono::steady_clock::now() < until;) {
            if (const auto r = client.Get(path.c_str())) {
                status = r->status;
                if (status == 200) return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
    });
    t.join();
    return status;
}

/// Two namespaces "robot" and "station" joined by a veth pair, removed with this.
class TwoHosts {
public:
    TwoHosts() {
        const std::string id = std::to_string(::getpid() % 100000);
        robot_ns = "nbvr" + id, station_ns = "nbvs" + id;
        const std::string net = "10.213." + std::to_string(::getpid() % 250);
        robot_ip = net + ".1", station_ip = net + ".2";
        const std::string a = "nbv" + id + "r", b = "nbv" + id + "s";
        for (const std::string& c : {"ip netns add " + robot_ns, "ip netns add " + station_ns,
                                     "ip link add " + a + " type veth peer name " + b, "ip link set " + a + " netns " + robot_ns,
                                     "ip link set " + b + " netns " + station_ns,
                                     "ip -n " + robot_ns + " addr add " + robot_ip + "/24 dev " + a,
                                     "ip -n " + station_ns + " addr add " + station_ip + "/24 dev " + b,
                                     "ip -n " + robot_ns + " link set " + a + " up", "ip -n " + station_ns + " link set " + b + " up",
                                     "ip -n " + robot_ns + " link set lo up", "ip -n " + station_ns + " link set lo up"}) {
            const testing::CliRun r = shell(c);
            if (r.exit_code != 0) {
                why_not = "`" + c + "`: " + r.output;
                return;
            }
        }
        ok = true;
    }
    ~TwoHosts() {
        shell("ip netns del " + robot_ns);
        shell("ip netns del " + station_ns);
    }
    /// `ip netns exec NS env ROS_MASTER_URI=... ROS_IP=IP ROS_HOME=...` before a command.
    std::vector<std::string> in(const std::string& ns, const std::string& ip, const fs::path& home) const {
        return {"netns", "exec", ns, "env", "ROS_MASTER_URI=http://" + robot_ip + ":11311", "ROS_IP=" + ip,
                "ROS_HOME=" + home.string()};
    }
    bool ok = false;
    std::string why_not, robot_ns, station_ns, robot_ip, station_ip;
};

TEST(StationRosTwoHosts, TheRobotAndTheStationTalkAcrossANetworkLink) {
    const TwoHosts hosts;
    if (!hosts.ok) GTEST_SKIP() << "no network namespaces here (they need root and iproute2): " << hosts.why_not;
    const fs::path dir = testing::temp_dir("ros-two-hosts"), home = dir / "ros-home";
    fs::create_directories(home);
    std::vector<std::string> core = hosts.in(hosts.robot_ns, hosts.robot_ip, home);
    core.insert(core.end(), {"roscore", "-p", "11311"});
    testing::StationProcess master("ip", core, dir / "roscore.log");
    ASSERT_TRUE(master.started());
    for (int i = 0; i < 300 && testing::read_file(dir / "roscore.log").find("started core service") == std::string::npos; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_NE(testing::read_file(dir / "roscore.log").find("started core service"), std::string::npos) << testing::read_file(dir / "roscore.log");

    std::vector<std::string> sim = hosts.in(hosts.robot_ns, hosts.robot_ip, home);
    sim.insert(sim.end(), {NBV_STATION_EXE, "sim-robot", "--ros", "--world", testing::two_rooms_world_file().string(), "--start", "2,2,0"});
    testing::StationProcess robot("ip", sim, dir / "sim-robot.log");
    ASSERT_TRUE(robot.started());

    // The station on the other host, supervised on the web there, watched from the robot's host.
    const fs::path session = dir / "session";
    const int port = 8088;
    std::vector<std::string> explore = hosts.in(hosts.station_ns, hosts.station_ip, home);
    explore.insert(explore.end(), {NBV_STATION_EXE, "explore", "--ros", "--start", "2,2,0", "--max-scans", "2", "--out",
                                   session.string(), "--web", hosts.station_ip + ":" + std::to_string(port), "--auto",
                                   "--exit-when-done"});
    testing::StationProcess station("ip", explore, dir / "explore.log");
    ASSERT_TRUE(station.started());
    EXPECT_EQ(get_from(hosts.robot_ns, hosts.station_ip, port, "/api/state", 60.0), 200) << testing::read_file(dir / "explore.log");
    ASSERT_EQ(station.wait_exit(180.0), 3) << testing::read_file(dir / "explore.log") << testing::read_file(dir / "sim-robot.log");
    const nlohmann::json poses = nlohmann::json::parse(std::ifstream(session / "poses.json"));
    ASSERT_EQ(poses["scans"].size(), 2u);
    for (const nlohmann::json& scan : poses["scans"]) EXPECT_TRUE(scan["registered"].get<bool>()) << scan.dump();
    std::printf("across %s <-> %s: 2 images explored and registered, the web station's state fetched across the link\n",
                hosts.robot_ip.c_str(), hosts.station_ip.c_str());
}

}  // namespace
}  // namespace nbv
