// Deployment manifests and hyq_launch (components/launcher/include/hyq/launcher/manifest.hpp).
// The onboard/offboard manifest runs across two "computers": two Linux
// network namespaces joined by a veth pair (docs/architecture.md, "Deployment").
#include <gmock/gmock.h>
#include <unistd.h>

#include <algorithm>
#include <array>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "harness.hpp"
#include "hyq/launcher/manifest.hpp"
#include "hyq/mcap/reader.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string shipped(const std::string& name) { return (fs::path(HYQ_SOURCE_DIR) / "deploy/manifests" / name).string(); }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

int sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

// hyq_launch with these arguments, its output to log
hyq::launcher::ChildSpec launch(std::vector<std::string> args, const fs::path& log) {
  hyq::launcher::ChildSpec spec;
  spec.name = "launch";
  spec.executable = hyq::test::bin("hyq_launch");
  spec.args = std::move(args);
  spec.log_path = log.string();
  return spec;
}

}  // namespace

TEST(Manifest, TheShippedManifestsReadAndGiveEveryProcessTheCommonOptions) {
  for (const char* name : {"local.yaml", "onboard_offboard.yaml"}) {
    const auto m = hyq::launcher::read_manifest(hyq::runtime::Config::load(shipped(name)));
    ASSERT_FALSE(m.hosts.empty()) << name;
    for (const auto& [host_name, host] : m.hosts)
      for (const auto& p : host.processes) {
        const auto spec = hyq::launcher::child_spec(p, host, 17, "/opt/hyq/bin", "/opt/hyq/config", "/var/log/hyq");
        EXPECT_TRUE(fs::exists(hyq::test::bin(p.executable))) << name << ": " << p.executable;
        EXPECT_EQ(spec.executable, "/opt/hyq/bin/" + p.executable);
        const std::vector<std::string> common{"--name", p.name, "--domain", "17", "--profile", host.profile};
        EXPECT_TRUE(std::equal(common.begin(), common.end(), spec.args.begin())) << name << ": " << p.name;
        EXPECT_EQ(spec.log_path, "/var/log/hyq/" + p.name + ".log");
      }
  }
  const auto m = hyq::launcher::read_manifest(hyq::runtime::Config::load(shipped("onboard_offboard.yaml")));
  EXPECT_EQ(m.hosts.at("onboard").profile, "hyq.udp");
  EXPECT_EQ(m.hosts.at("offboard").profile, "hyq.udp");
}

TEST(Manifest, AManifestThatCannotWorkNamesTheFileAndTheKey) {
  const auto error = [](const std::string& text) {
    try {
      hyq::launcher::read_manifest(hyq::runtime::Config::from_string(text, "m.yaml"));
    } catch (const hyq::runtime::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("hosts: {}\n"), ::testing::HasSubstr("m.yaml: key 'hosts'"));
  EXPECT_THAT(error("hosts: {a: {processes: []}}\n"), ::testing::HasSubstr("'hosts.a.processes'"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim}, {executable: hyq_sim}]}}\n"),
              ::testing::HasSubstr("used twice"));
  EXPECT_THAT(error("hosts: {a: {profile: hyq, processes: [{executable: hyq_sim, nice: 40}]}}\n"),
              ::testing::HasSubstr("'hosts.a.processes[0].nice'"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim, arg: [--realtime]}]}}\n"),
              ::testing::HasSubstr("m.yaml: unknown key 'hosts.a.processes[0].arg'"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim}]}}\nhost: {b: {}}\n"),
              ::testing::HasSubstr("m.yaml: unknown key 'host.b'"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim, args: [--domain, '3']}]}}\n"),
              ::testing::HasSubstr("must not give --domain"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim, name: ../x}]}}\n"),
              ::testing::HasSubstr("'hosts.a.processes[0].name' must be letters"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim, cpus: [1, 1]}]}}\n"),
              ::testing::HasSubstr("names CPU 1 twice"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim, set: {'phases[0].kind': x}}]}}\n"),
              ::testing::HasSubstr("without '=', '[' or ']'"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim}]}, b: {processes: [{executable: hyq_sim}]}}\n"),
              ::testing::HasSubstr("used on another host too"));
  const std::string one = "hosts: {a: {processes: [{executable: hyq_sim}]}}\n";
  EXPECT_THAT(error(one + "discovery: {server: {host: b, address: 10.0.0.1}}\n"),
              ::testing::HasSubstr("'discovery.server.host' 'b' is not one of the hosts"));
  EXPECT_THAT(error(one + "discovery: {server: {host: a, address: robot.local}}\n"),
              ::testing::HasSubstr("'discovery.server.address' must be an IPv4 address"));
  EXPECT_THAT(error(one + "discovery: {server: {host: a, address: 10.0.0.1, port: 70000}}\n"),
              ::testing::HasSubstr("'discovery.server.port'"));
  EXPECT_THAT(error(one + "discovery: {servers: {host: a}}\n"), ::testing::HasSubstr("unknown key 'discovery.servers"));
  EXPECT_THAT(error(one + "discovery: {peers: [10.0.0.1, robot.local]}\n"),
              ::testing::HasSubstr("'discovery.peers' must be IPv4 addresses ('robot.local')"));
  EXPECT_THAT(error(one + "discovery: {peers: []}\n"), ::testing::HasSubstr("'discovery.peers' must name the hosts"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim, args: [--peers, 10.0.0.1]}]}}\n"),
              ::testing::HasSubstr("must not give --peers"));
  EXPECT_THAT(error(one + "discovery: {peers: [10.0.0.1], server: {host: a, address: 10.0.0.1}}\n"),
              ::testing::HasSubstr("gives both peers and server"));
  EXPECT_THAT(error("hosts: {a: {processes: [{executable: hyq_sim, args: [--discovery-server, '1.2.3.4:5']}]}}\n"),
              ::testing::HasSubstr("must not give --discovery-server"));
}

// A discovery setting that cannot work stops a process at start, in one line.
TEST(Discovery, ABadPeerOrServerAddressStopsAProcessAtStart) {
  const fs::path dir = fs::temp_directory_path() / ("hyq-discovery-bad-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--peers", "10.0.0.1,robot.local"}, "'robot.local' is not an IPv4 address"},
      {{"--discovery-server", "robot.local"}, "not a list of IPv4 ADDRESS:PORT"},
      {{"--discovery-server", "10.0.0.1:99999"}, "not a list of IPv4 ADDRESS:PORT"},
      {{"--discovery-server", ";"}, "not a list of IPv4 ADDRESS:PORT"},
      {{"--peers", "10.0.0.1", "--discovery-server", "10.0.0.1:11811"}, "give one of them"}};
  for (std::size_t k = 0; k <= cases.size(); ++k) {
    // the last: Fast DDS's own variable would override --peers
    const bool env = k == cases.size();
    const auto& [args, message] =
        env ? std::pair<std::vector<std::string>, std::string>{{"--peers", "10.0.0.1"},
                                                               "ROS_DISCOVERY_SERVER=10.9.9.9:11811 is set"}
            : cases[k];
    hyq::launcher::ProcessGroup group;
    hyq::launcher::ChildSpec spec;
    spec.name = "control";
    spec.executable = hyq::test::bin("hyq_sim_control");
    if (env) spec.env["ROS_DISCOVERY_SERVER"] = "10.9.9.9:11811";
    spec.args = {"pause", "--timeout", "1"};
    spec.args.insert(spec.args.end(), args.begin(), args.end());
    spec.log_path = (dir / "control.log").string();
    const auto ended = group.wait(group.start(spec), 20s);
    EXPECT_EQ(ended.code, 2) << message;
    const std::string log = read_text(spec.log_path);
    EXPECT_THAT(log, ::testing::HasSubstr("hyq_sim_control: error: "));
    EXPECT_THAT(log, ::testing::HasSubstr(message));
  }
  fs::remove_all(dir);
}

// With `discovery: server:`, the server's host starts hyq_discovery_server
// first, and every process of every host is its client.
TEST(Manifest, ADiscoveryServerComesFirstOnItsHostAndEveryProcessIsItsClient) {
  const fs::path file = fs::temp_directory_path() / ("hyq-discovery-" + std::to_string(getpid()) + ".yaml");
  write_file(file, "extends: " + shipped("onboard_offboard.yaml") +
                       "\ndiscovery: {server: {host: onboard, address: 10.1.2.3}}\n");
  const auto m = hyq::launcher::read_manifest(hyq::runtime::Config::load(file.string()));
  fs::remove(file);
  const auto& onboard = m.hosts.at("onboard").processes;
  ASSERT_FALSE(onboard.empty());
  EXPECT_EQ(onboard.front().executable, "hyq_discovery_server");
  EXPECT_THAT(onboard.front().args, ::testing::ElementsAre("--listen", "10.1.2.3:11811"));
  for (const auto& [name, host] : m.hosts)
    for (const auto& p : host.processes) {
      const auto spec = hyq::launcher::child_spec(p, host, m.domain, "/bin", "/config", "");
      const bool client = std::find(spec.args.begin(), spec.args.end(), "--discovery-server") != spec.args.end();
      EXPECT_EQ(client, !p.is_discovery_server) << name << " " << p.name;
    }
  for (const auto& p : m.hosts.at("offboard").processes) EXPECT_NE(p.executable, "hyq_discovery_server");
}

TEST(Launch, AnUnknownHostStopsItNamingTheHosts) {
  hyq::launcher::ProcessGroup group;
  const fs::path log = fs::temp_directory_path() / ("hyq-launch-host-" + std::to_string(getpid()) + ".log");
  const auto i = group.start(launch({shipped("local.yaml"), "--host", "robot"}, log));
  const auto info = group.wait(i, 20s);
  ASSERT_TRUE(info.exited);
  EXPECT_EQ(info.code, 2);
  EXPECT_THAT(read_text(log.string()), ::testing::HasSubstr("no host 'robot' (hosts: local)"));
  fs::remove(log);
}

TEST(Launch, AMissingExecutableStopsItBeforeAnythingStarts) {
  const fs::path dir = fs::temp_directory_path() / ("hyq-launch-exe-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string manifest = write_file(
      dir / "m.yaml",
      "hosts:\n  a:\n    processes:\n      - {executable: hyq_recorder}\n      - {executable: hyq_no_such}\n");
  hyq::launcher::ProcessGroup group;
  const auto i =
      group.start(launch({manifest, "--host", "a", "--log-dir", (dir / "logs").string()}, dir / "launch.log"));
  const auto info = group.wait(i, 20s);
  ASSERT_TRUE(info.exited);
  EXPECT_EQ(info.code, 2);
  EXPECT_THAT(read_text((dir / "launch.log").string()), ::testing::HasSubstr("hyq_no_such: no executable"));
  EXPECT_FALSE(fs::exists(dir / "logs" / "hyq_recorder.log"));  // the recorder was not started
  fs::remove_all(dir);
}

TEST(Launch, ListGivesCommandLinesAShellReadsBackWordForWord) {
  const fs::path dir = fs::temp_directory_path() / ("hyq-launch-list-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string manifest =
      write_file(dir / "m.yaml",
                 "hosts:\n  a:\n    processes:\n      - {executable: hyq_recorder, args: [-o, \"it's a trace.mcap\"],"
                 " set: {note: {a: [1, 2]}}}\n");
  const std::string out = (dir / "list.txt").string();
  ASSERT_EQ(std::system((hyq::test::bin("hyq_launch") + " " + manifest + " --list --domain 7 > " + out).c_str()), 0);
  std::ifstream in(out);
  std::string host_line, command;
  std::getline(in, host_line);
  std::getline(in, command);
  EXPECT_EQ(host_line, "a (profile hyq):");
  // the shell's words, one per line
  const std::string words = (dir / "words.txt").string();
  std::ofstream(dir / "cmd.sh") << "printf '%s\\n' " << command << " > '" << words << "'\n";
  ASSERT_EQ(std::system(("sh " + (dir / "cmd.sh").string()).c_str()), 0);
  std::ifstream w(words);
  std::vector<std::string> got;
  for (std::string l; std::getline(w, l);) got.push_back(l);
  const std::vector<std::string> want{hyq::test::bin("hyq_recorder"),
                                      "--name",
                                      "hyq_recorder",
                                      "--domain",
                                      "7",
                                      "--profile",
                                      "hyq",
                                      "-o",
                                      "it's a trace.mcap",
                                      "--set",
                                      "note={a: [1, 2]}"};
  EXPECT_EQ(got, want);
  fs::remove_all(dir);
}

// A process that ends is reported and the others go on (one can be swapped
// by hand); hyq_launch then says, by its exit status, that not all ended
// cleanly.
TEST(Launch, AProcessThatEndsIsReportedAndTheOthersGoOn) {
  const fs::path dir = fs::temp_directory_path() / ("hyq-launch-ends-" + std::to_string(getpid()));
  fs::create_directories(dir);
  hyq::launcher::DomainLease lease;
  const std::string manifest = write_file(dir / "m.yaml",
                                          "hosts:\n  a:\n    processes:\n"
                                          "      - {executable: hyq_joint_impedance}\n"
                                          "      - {executable: hyq_sim, set: {no_such_key: 1}}\n");
  hyq::launcher::ProcessGroup group;
  const auto i = group.start(launch(
      {manifest, "--host", "a", "--domain", std::to_string(lease.domain()), "--log-dir", (dir / "logs").string()},
      dir / "launch.log"));
  const bool reported = hyq::test::System::wait_until(
      [&] { return read_text((dir / "launch.log").string()).find("hyq_sim ended with status 2") != std::string::npos; },
      20s);
  EXPECT_TRUE(reported) << read_text((dir / "launch.log").string());
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(group.running(i)) << "hyq_launch ended with the joint impedance still to run";
  const auto info = group.stop(i);
  EXPECT_EQ(info.code, 1);  // not every process ended cleanly
  EXPECT_THAT(read_text((dir / "launch.log").string()), ::testing::HasSubstr("not every process ended cleanly"));
  fs::remove_all(dir);
}

// Two network namespaces stand in for the robot's computer and an offboard
// one: joined by a veth pair, with multicast over it (DDS's simple
// discovery); or on two subnets behind a router (a third namespace), which
// forwards unicast but not multicast, as most do, so that only a discovery
// server joins the hosts. Needs root (network namespaces); skipped, saying
// so, without it.
class TwoHosts : public ::testing::Test {
 protected:
  explicit TwoHosts(bool routed = false) : routed_(routed) {}
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root for network namespaces";
    const std::string id = std::to_string(getpid());  // <= 7 digits: interface names stay within 15 characters
    ns_ = {"hyq-on-" + id, "hyq-off-" + id};
    router_ = "hyq-rt-" + id;
    veth_ = {"hqa" + id, "hqb" + id};
    for (const auto& n : {ns_[0], ns_[1], router_})
      sh("ip netns del " + n);  // a stale one of a killed run with this pid
    if (sh("ip netns add " + ns_[0]) != 0) GTEST_SKIP() << "ip netns add failed (no iproute2, or not permitted)";
    made_.push_back(ns_[0]);
    for (const auto& n : routed_ ? std::vector<std::string>{ns_[1], router_} : std::vector<std::string>{ns_[1]}) {
      ASSERT_EQ(sh("ip netns add " + n), 0);
      made_.push_back(n);
    }
    for (int k = 0; k < 2; ++k) {
      const std::string n = "ip -n " + ns_[k] + " ";
      if (routed_) {
        // host k on subnet k + 1, the router at .1 of each
        const std::string r = "hqr" + std::to_string(k) + id;
        ASSERT_EQ(
            sh("ip link add " + veth_[k] + " netns " + ns_[k] + " type veth peer name " + r + " netns " + router_), 0);
        ASSERT_EQ(sh("ip -n " + router_ + " addr add " + subnet(k) + "1/24 dev " + r), 0);
        ASSERT_EQ(sh("ip -n " + router_ + " link set " + r + " up"), 0);
      } else if (k == 0) {
        ASSERT_EQ(sh("ip link add " + veth_[0] + " netns " + ns_[0] + " type veth peer name " + veth_[1] + " netns " +
                     ns_[1]),
                  0);
      }
      ASSERT_EQ(sh(n + "addr add " + address(k) + "/24 dev " + veth_[k]), 0);
      ASSERT_EQ(sh(n + "link set " + veth_[k] + " up"), 0);
      ASSERT_EQ(sh(n + "link set lo up"), 0);
      if (routed_)
        ASSERT_EQ(sh(n + "route add default via " + subnet(k) + "1"), 0);
      else
        ASSERT_EQ(sh(n + "route add 224.0.0.0/4 dev " + veth_[k]), 0);  // DDS discovery: multicast over the veth
    }
    if (routed_) {
      ASSERT_EQ(sh("ip -n " + router_ + " link set lo up"), 0);
      ASSERT_EQ(sh("ip netns exec " + router_ + " sysctl -qw net.ipv4.ip_forward=1"), 0);
    }
    // A link set up is "up" only some 0.9 s later (the kernel's link watch),
    // and a participant started before that never uses the interface (Fast
    // DDS 2.9 reads the interfaces once): in the routed walk none found the
    // other host in 60 s. Wait for every link.
    for (int k = 0; k < 2; ++k) {
      ASSERT_TRUE(link_up(ns_[static_cast<size_t>(k)], veth_[static_cast<size_t>(k)])) << veth_[static_cast<size_t>(k)];
      if (routed_) {
        const std::string r = "hqr" + std::to_string(k) + id;
        ASSERT_TRUE(link_up(router_, r)) << r;
      }
    }
  }
  void TearDown() override {
    for (const auto& n : made_) sh("ip netns del " + n);
  }
  static bool link_up(const std::string& ns, const std::string& ifname) {
    for (const auto until = std::chrono::steady_clock::now() + 5s; std::chrono::steady_clock::now() < until;) {
      const std::string cmd = "ip netns exec " + ns + " cat /sys/class/net/" + ifname + "/operstate";
      FILE* f = popen(cmd.c_str(), "r");
      char state[32] = {0};
      if (f && std::fscanf(f, "%31s", state) != 1) state[0] = 0;
      if (f) pclose(f);
      if (std::string(state) == "up") return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }
  std::string subnet(int k) const { return routed_ ? "10.232." + std::to_string(k + 1) + "." : "10.231.0."; }
  std::string address(int k) const { return subnet(k) + (routed_ ? "2" : std::to_string(k + 1)); }
  hyq::launcher::ChildSpec in_namespace(int k, const std::string& name, std::vector<std::string> command,
                                        const fs::path& log) const {
    hyq::launcher::ChildSpec spec;
    spec.name = name;
    spec.executable = fs::exists("/usr/sbin/ip") ? "/usr/sbin/ip" : "/sbin/ip";
    spec.args = {"netns", "exec", ns_[static_cast<size_t>(k)]};
    spec.args.insert(spec.args.end(), command.begin(), command.end());
    spec.log_path = log.string();
    return spec;
  }
  // Runs onboard_offboard.yaml, plus `extra` manifest text, on the two
  // namespaces until the walk begins: the offboard recorder, balancer and
  // motion generator work on the onboard robot's states while the onboard
  // joint impedance follows the offboard balancer.
  void walk_across(const std::string& extra);

  bool routed_;
  std::array<std::string, 2> ns_, veth_;  // veth_[k]: host k's interface
  std::string router_;
  std::vector<std::string> made_;
};

class TwoHostsBehindARouter : public TwoHosts {
 protected:
  TwoHostsBehindARouter() : TwoHosts(true) {}
};

void TwoHosts::walk_across(const std::string& extra) {
  const fs::path dir = fs::temp_directory_path() / ("hyq-two-hosts-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path trace = dir / "offboard.mcap";
  // the shipped manifest with the trace in the test's directory, and without
  // the real-time priorities (the other tests share the machine)
  std::string text = "extends: " + shipped("onboard_offboard.yaml") + "\n" + extra + "hosts:\n";
  for (const auto& [host, exes] : std::map<std::string, std::vector<std::string>>{
           {"onboard", {"hyq_joint_impedance", "hyq_estimator", "hyq_sim"}},
           {"offboard", {"hyq_recorder", "hyq_balancer", "hyq_motion_generator"}}}) {
    text += "  " + host + ":\n    processes:\n";
    for (const auto& exe : exes)
      text += "      - {executable: " + exe + ", nice: 0, rt_priority: 0" +
              (exe == "hyq_recorder" ? ", args: [-o, " + trace.string() + "]" : std::string()) + "}\n";
  }
  const std::string manifest = write_file(dir / "manifest.yaml", text);
  hyq::launcher::DomainLease lease;
  hyq::launcher::ProcessGroup group;
  std::size_t host[2];
  const char* names[2] = {"onboard", "offboard"};
  for (int k = 0; k < 2; ++k)
    host[k] = group.start(in_namespace(k, names[k],
                                       {hyq::test::bin("hyq_launch"), manifest, "--host", names[k], "--domain",
                                        std::to_string(lease.domain()), "--log-dir", (dir / names[k]).string()},
                                       dir / (std::string(names[k]) + ".log")));
  // the walk begins: the offboard motion generator moves along the line,
  // which needs the onboard estimator's states and the onboard impedance
  // following the offboard balancer's references
  const std::string mg_log = (dir / "offboard" / "hyq_motion_generator.log").string();
  bool walking = false;
  for (const auto until = std::chrono::steady_clock::now() + 60s;
       !walking && std::chrono::steady_clock::now() < until;) {
    std::this_thread::sleep_for(200ms);
    walking = read_text(mg_log).find("move_along_line") != std::string::npos;
  }
  std::this_thread::sleep_for(2s);
  // bytes the offboard side received over the veth: the topics crossed the
  // "network", not shared memory (both namespaces share /dev/shm)
  const auto rx_bytes = [&] {
    const std::string cmd = "ip netns exec " + ns_[1] + " cat /sys/class/net/" + veth_[1] + "/statistics/rx_bytes";
    FILE* f = popen(cmd.c_str(), "r");
    long long n = 0;
    if (f && std::fscanf(f, "%lld", &n) != 1) n = 0;
    if (f) pclose(f);
    return n;
  };
  const long long received = rx_bytes();
  for (const auto k : {1, 0}) group.stop(host[k]);
  EXPECT_GT(received, 1000000) << "bytes over the veth";
  std::cout << "offboard received " << received << " bytes over the veth" << std::endl;
  EXPECT_TRUE(walking) << read_text(mg_log);
  EXPECT_THAT(read_text((dir / "offboard" / "hyq_balancer.log").string()), ::testing::HasSubstr("balancing on RF_LH"));
  // the offboard hyq_sim_control resumed the onboard simulator once all were up
  EXPECT_THAT(read_text((dir / "offboard" / "hyq_sim_control.log").string()), ::testing::HasSubstr("sent resume"));
  // every process of both hosts ended cleanly (hyq_launch: 1 otherwise)
  for (int k = 0; k < 2; ++k)
    EXPECT_EQ(group.info(host[k]).code, 0)
        << names[k] << ": " << read_text((dir / (std::string(names[k]) + ".log")).string());

  // the offboard trace holds the onboard topics
  ASSERT_TRUE(fs::exists(trace));
  hyq::mcap::Reader reader(trace.string());
  std::map<std::string, std::size_t> count;
  reader.read_messages([&](const hyq::mcap::MessageView& m) { ++count[m.channel->topic]; });
  EXPECT_GT(count["hyq/robot/joint_state"], 2000u);     // onboard, 1 kHz
  EXPECT_GT(count["hyq/robot/torque_command"], 2000u);  // onboard, 1 kHz
  EXPECT_GT(count["hyq/estimator/base_state"], 2000u);  // onboard
  EXPECT_GT(count["hyq/motion/command"], 500u);         // offboard, 250 Hz
  if (!HasFailure()) fs::remove_all(dir);
}

TEST_F(TwoHosts, TheOnboardOffboardManifestWalksAcrossTwoNetworkNamespaces) { walk_across(""); }

// Behind a router, simple discovery by multicast does not join the hosts:
// the offboard hyq_sim_control never sees the onboard simulator. By unicast
// to the hosts' addresses it does, and through a discovery server on the
// onboard host too.
TEST_F(TwoHostsBehindARouter, UnicastPeersOrADiscoveryServerJoinThem) {
  const fs::path dir = fs::temp_directory_path() / ("hyq-no-multicast-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  hyq::launcher::DomainLease lease;
  const std::string domain = std::to_string(lease.domain()), server = address(0) + ":11811";
  // UDP only: the default profile's shared memory crosses network namespaces
  const std::vector<std::string> common = {"--domain", domain, "--profile", "hyq.udp"};
  for (const std::string tag : {"multicast", "peers", "server"}) {
    const bool with_server = tag == "server", joined = tag != "multicast";
    hyq::launcher::ProcessGroup group;
    std::vector<std::string> client;
    if (tag == "peers") client = {"--peers", address(0) + "," + address(1)};
    if (with_server) {
      group.start(in_namespace(0, "server",
                               {hyq::test::bin("hyq_discovery_server"), "--listen", server, "--profile", "hyq.udp"},
                               dir / (tag + "-discovery.log")));
      client = {"--discovery-server", server};
    }
    std::vector<std::string> sim = {hyq::test::bin("hyq_sim"), "--realtime", "--set", "start_paused=true"};
    const auto with_common = [&](std::vector<std::string> cmd) {
      for (const auto& extra : {common, client}) cmd.insert(cmd.end(), extra.begin(), extra.end());
      return cmd;
    };
    sim = with_common(sim);
    const std::size_t sim_index = group.start(in_namespace(0, "sim", sim, dir / (tag + "-sim.log")));
    std::vector<std::string> control = {
        hyq::test::bin("hyq_sim_control"), "resume", "--wait-for", "hyq_sim", "--timeout", joined ? "30" : "5"};
    control = with_common(control);
    const std::size_t c = group.start(in_namespace(1, "control", control, dir / (tag + "-control.log")));
    const auto ended = group.wait(c, 40s);
    EXPECT_TRUE(ended.exited) << tag;
    EXPECT_EQ(ended.code, joined ? 0 : 1) << tag << ": " << read_text((dir / (tag + "-control.log")).string());
    // not found, not gone: the simulator ran (paused) all along
    EXPECT_TRUE(group.running(sim_index)) << tag << ": " << read_text((dir / (tag + "-sim.log")).string());
    const std::string sim_log = read_text((dir / (tag + "-sim.log")).string());
    EXPECT_EQ(sim_log.find("resumed") != std::string::npos, joined) << tag << ": " << sim_log;
    // stopped as hyq_launch stops them: SIGINT first (a SIGKILL can leave
    // shared-memory locks behind), the server last
    for (std::size_t i = group.size(); i-- > 0;) EXPECT_FALSE(group.stop(i).killed) << tag;
  }
  if (!HasFailure()) fs::remove_all(dir);
}

TEST_F(TwoHostsBehindARouter, TheManifestWalksWithUnicastDiscovery) {
  walk_across("discovery: {peers: [" + address(0) + ", " + address(1) + "]}\n");
}

// The whole walk across the router, through the manifest's discovery server.
TEST_F(TwoHostsBehindARouter, TheManifestWalksThroughItsDiscoveryServer) {
  walk_across("discovery: {server: {host: onboard, address: " + address(0) + "}}\n");
}

// The service unit of deploy/systemd parses as systemd reads it (skipped
// where systemd-analyze is not installed).
TEST(ServiceUnit, TheHostUnitVerifies) {
  if (sh("command -v systemd-analyze") != 0) GTEST_SKIP() << "systemd-analyze is not installed";
  const fs::path dir = fs::temp_directory_path() / ("hyq-unit-" + std::to_string(getpid()));
  fs::create_directories(dir);
  fs::copy_file(fs::path(HYQ_SOURCE_DIR) / "deploy/systemd/hyq-host@.service", dir / "hyq-host@.service",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(sh("systemd-analyze verify " + (dir / "hyq-host@onboard.service").string()), 0);
  fs::remove_all(dir);
}
