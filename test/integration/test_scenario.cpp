// The stand scenario end to end through the runner: its trace holds every
// topic the run's processes publish at the right rates, opens in an
// independent MCAP reader, and two lockstep runs with one seed give the
// same ground truth (stand's chain and the whole balance chain's).
#include <hyq/msgs/StatusPubSubTypes.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "harness.hpp"
#include "hyq/mcap/reader.hpp"

namespace {

using hyq::test::bin;
namespace fs = std::filesystem;

fs::path out_dir(const std::string& name) {
  return fs::temp_directory_path() / ("hyq-scenario-" + name + "-" + std::to_string(getpid()));
}

// The exit status of hyq_scenario (0: passed, 1: ran but failed its criteria).
int run_scenario(const std::string& name, const fs::path& out, double duration_s, int seed) {
  const std::string cmd = bin("hyq_scenario") + " " + name + " --lockstep --quiet --duration " +
                          std::to_string(duration_s) + " --seed " + std::to_string(seed) + " --out " + out.string() +
                          " > " + (out.string() + ".log") + " 2>&1";
  fs::create_directories(out);
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
int run_stand(const fs::path& out, double duration_s, int seed) { return run_scenario("stand", out, duration_s, seed); }

// A topic's payloads by stamp, without the session id (random per run).
std::map<std::uint64_t, std::string> payloads(const fs::path& trace, const std::string& topic) {
  hyq::mcap::Reader reader(trace.string());
  const auto* ch = reader.find_channel(topic);
  EXPECT_NE(ch, nullptr);
  std::map<std::uint64_t, std::string> out;
  if (!ch) return out;
  std::set<std::uint16_t> ids{ch->id};
  reader.read_messages(
      [&](const hyq::mcap::MessageView& m) {
        std::string bytes(reinterpret_cast<const char*>(m.data), m.size);
        bytes.replace(4 + 16, 8, 8, '\0');  // header.session_id
        out[m.publish_time] = bytes;
      },
      &ids);
  return out;
}
// Every status in a trace, in order; false if the trace has no status channel.
bool for_each_status(const fs::path& trace, const std::function<void(const hyq::msg::Status&)>& f) {
  hyq::mcap::Reader reader(trace.string());
  const auto* ch = reader.find_channel("hyq/system/status");
  if (!ch) return false;
  std::set<std::uint16_t> ids{ch->id};
  hyq::msg::StatusPubSubType type;
  reader.read_messages(
      [&](const hyq::mcap::MessageView& m) {
        eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(m.size));
        std::memcpy(payload.data, m.data, m.size);
        payload.length = static_cast<std::uint32_t>(m.size);
        hyq::msg::Status s;
        if (type.deserialize(&payload, &s)) f(s);
      },
      &ids);
  return true;
}

// A counter of a process's last status in a trace.
std::uint64_t last_counter(const fs::path& trace, const std::string& process, const std::string& counter) {
  std::uint64_t value = 0;
  EXPECT_TRUE(for_each_status(trace, [&](const hyq::msg::Status& s) {
    if (s.name().to_string() != process) return;
    for (const auto& c : s.counters())
      if (c.name().to_string() == counter) value = c.value();
  })) << trace;
  return value;
}
std::map<std::uint64_t, std::string> ground_truth(const fs::path& trace) {
  return payloads(trace, "hyq/sim/ground_truth");
}

TEST(Scenario, StandTraceHasEveryTopicAtItsRateAndOpensInAnIndependentReader) {
  const auto out = out_dir("trace");
  const double duration = 3.0;
  ASSERT_EQ(run_stand(out, duration, 1), 0) << "see " << out << ".log";
  const auto trace = out / "trace.mcap";
  ASSERT_TRUE(fs::exists(trace));
  ASSERT_TRUE(fs::exists(out / "metrics.json"));

  hyq::mcap::Reader reader(trace.string());
  ASSERT_TRUE(reader.statistics().has_value());
  std::map<std::string, std::uint64_t> counts;
  for (const auto& [id, ch] : reader.channels()) {
    const auto it = reader.statistics()->channel_message_counts.find(id);
    counts[ch.topic] = it == reader.statistics()->channel_message_counts.end() ? 0 : it->second;
  }
  // the 1 kHz topics: 1000 +- 10 per second of robot time (plus the state at t = 0)
  for (const char* t : {"hyq/robot/joint_state", "hyq/robot/imu", "hyq/sim/ground_truth", "hyq/robot/torque_command"}) {
    EXPECT_GE(counts[t], static_cast<std::uint64_t>(990 * duration)) << t;
    EXPECT_LE(counts[t], static_cast<std::uint64_t>(1010 * duration) + 1) << t;
  }
  // every other topic the run's processes publish
  EXPECT_GE(counts["hyq/system/status"], 3u);
  EXPECT_GE(counts["hyq/sim/control"], 1u);
  // which processes reported status
  std::set<std::string> reporters;
  ASSERT_TRUE(for_each_status(trace, [&](const hyq::msg::Status& s) { reporters.insert(s.name().to_string()); }));
  for (const char* p : {"hyq_sim", "hyq_joint_impedance", "hyq_recorder", "hyq_scenario"})
    EXPECT_TRUE(reporters.count(p)) << p << " has no status in the trace";

  // an independent reader (@mcap/core) opens it and agrees with the summary
  const fs::path tools = fs::path(HYQ_SOURCE_DIR) / "test/tools";
  if (!fs::exists(tools / "node_modules/@mcap/core")) GTEST_SKIP() << "npm test tools not installed";
  const std::string cmd = "node " + (tools / "mcap_check.mjs").string() + " " + trace.string() + " > " +
                          (out.string() + ".node.log") + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "see " << out << ".node.log";
  // and the project's own tool exports it
  const std::string csv = (out / "gt.csv").string();
  ASSERT_EQ(std::system((bin("hyq_trace") + " csv " + trace.string() + " hyq/sim/ground_truth -o " + csv).c_str()), 0);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find("base_position[2]"), std::string::npos) << header;
}

// Two ground truths, message by message.
void expect_identical(const fs::path& a, const fs::path& b, std::size_t min_messages) {
  const auto ga = ground_truth(a / "trace.mcap"), gb = ground_truth(b / "trace.mcap");
  ASSERT_GE(ga.size(), min_messages);
  ASSERT_EQ(ga.size(), gb.size());
  std::size_t differing = 0;
  for (const auto& [stamp, bytes] : ga) {
    const auto it = gb.find(stamp);
    if (it == gb.end() || it->second != bytes) {
      if (differing < 5) ADD_FAILURE() << "ground truth at t = " << stamp * 1e-9 << " s differs";
      ++differing;
    }
  }
  EXPECT_EQ(differing, 0u) << "of " << ga.size() << " ground-truth messages";
}

TEST(Scenario, LockstepRunsWithOneSeedGiveIdenticalGroundTruth) {
  const auto a = out_dir("det-a"), b = out_dir("det-b");
  ASSERT_EQ(run_stand(a, 2.0, 7), 0) << "see " << a << ".log";
  ASSERT_EQ(run_stand(b, 2.0, 7), 0) << "see " << b << ".log";
  expect_identical(a, b, 2000);
}

// The whole balance chain (simulator with sensor noise, estimator, balancer,
// motion generator, impedance) through the lift-off into balancing: every
// consumer waits for the first input of each producer too, so the runs agree
// from the first step (before, the first reference and the first motion
// command raced their consumers, and the runs parted at t = 3 ms).
TEST(Scenario, LockstepRunsOfTheBalanceChainGiveIdenticalGroundTruth) {
  const auto a = out_dir("chain-a"), b = out_dir("chain-b");
  // 3.2 s: balancing has begun, short of the scenario's criteria (exit 1)
  auto text = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  for (const auto& d : {a, b}) {
    const int rc = run_scenario("balance_noise", d, 3.2, 5);
    ASSERT_TRUE(rc == 0 || rc == 1) << "see " << d << ".log";
    const std::string metrics = text(d / "metrics.json");
    EXPECT_NE(metrics.find("\"completed\": true"), std::string::npos) << d / "metrics.json";
    EXPECT_NE(metrics.find("\"processes_exited_cleanly\": true"), std::string::npos) << d / "metrics.json";
    // the run reached balancing on two feet, and no lockstep wait timed out
    // (a timeout lets a step go on without its input: the runs may then differ)
    EXPECT_NE(text(d / "logs" / "hyq_balancer.log").find("balancing on"), std::string::npos) << d / "logs";
    for (const char* p : {"hyq_joint_impedance", "hyq_balancer", "hyq_motion_generator"})
      EXPECT_EQ(text(d / "logs" / (std::string(p) + ".log")).find("did not come within"), std::string::npos)
          << p << " in " << d / "logs";
  }
  expect_identical(a, b, 3000);
}

// A process off the control loop (the estimator
// under a posture script, the recorder) that is starved of CPU loses nothing
// in lockstep: the simulator waits for its reported progress. Each is
// stopped (SIGSTOP) for 0.9 s, longer than the writers' history lasts at
// this speed (and shorter than the 1 s after which Fast DDS 2.9 gives up on
// a shared-memory lock that a stopped process may hold, and aborts the
// peer), and the estimates must equal an undisturbed run's, message by
// message, in a complete trace.
TEST(Scenario, AStoppedEstimatorOrRecorderLosesNothingInLockstep) {
  const auto a = out_dir("follow-a"), b = out_dir("follow-b");
  const double duration = 12.0;
  auto text = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  // `estimator`, with the control loop's bounded lockstep waits (0.2 s and
  // 0.5 s of wall time) long enough that no wait times out while a peer
  // is stalled, loaded by another test, or held up by a stopped process's
  // shared-memory lock: what is tested is that the followers lose nothing
  const fs::path spec = fs::temp_directory_path() / ("hyq-follow-" + std::to_string(getpid()) + ".yaml");
  {
    std::ofstream f(spec);
    f << "extends: " << HYQ_CONFIG_DIR << "/scenarios/estimator.yaml\n"
      << "name: estimator_followers\n"
      << "processes:\n"
      << "  - executable: hyq_joint_impedance\n"
      << "    set: {reference_timing.lockstep_wait_s: 5.0}\n"
      << "  - executable: hyq_sim\n"
      << "    set: {lockstep.timeout_s: 5.0}\n";
  }
  ASSERT_LE(run_scenario(spec.string(), a, duration, 3), 1) << "see " << a << ".log";

  fs::create_directories(b);
  const pid_t runner = fork();
  ASSERT_GE(runner, 0);
  if (runner == 0) {
    const std::string log = b.string() + ".log";
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    const std::string exe = bin("hyq_scenario"), d = std::to_string(duration);
    execl(exe.c_str(), exe.c_str(), spec.c_str(), "--lockstep", "--quiet", "--duration", d.c_str(), "--seed", "3",
          "--out", b.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  auto child = [&](const char* name) {
    const std::string cmd = "pgrep -P " + std::to_string(runner) + " -x " + name;
    for (int i = 0; i < 200; ++i) {
      if (FILE* f = popen(cmd.c_str(), "r")) {
        int pid = 0;
        const bool got = std::fscanf(f, "%d", &pid) == 1;
        pclose(f);
        if (got && pid > 0) return static_cast<pid_t>(pid);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return static_cast<pid_t>(0);
  };
  const pid_t estimator = child("hyq_estimator"), recorder = child("hyq_recorder");
  // whatever fails below: nothing is left stopped, and the runner is reaped
  struct Cleanup {
    pid_t runner, victims[2];
    bool reaped = false;
    ~Cleanup() {
      for (pid_t v : victims)
        if (v > 0) kill(v, SIGCONT);
      if (!reaped) {
        kill(runner, SIGTERM);
        waitpid(runner, nullptr, 0);
      }
    }
  } cleanup{runner, {estimator, recorder}};
  ASSERT_GT(estimator, 0);
  ASSERT_GT(recorder, 0);
  // a follower is waited for from its first report: stop them once the
  // estimate has converged (t = 0.5 s)
  for (int i = 0; i < 600 && text(b / "logs" / "hyq_estimator.log").find("converged") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  for (pid_t victim : {estimator, recorder}) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(victim, SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(900));
    kill(victim, SIGCONT);
  }
  int status = 0;
  ASSERT_EQ(waitpid(runner, &status, 0), runner);
  cleanup.reaped = true;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) <= 1) << "see " << b << ".log";

  for (const auto& d : {a, b}) {
    const std::string metrics = text(d / "metrics.json");
    EXPECT_NE(metrics.find("\"completed\": true"), std::string::npos) << d / "metrics.json";
    EXPECT_NE(metrics.find("\"trace_complete\": true"), std::string::npos) << d / "metrics.json";
    EXPECT_EQ(text(d / "logs" / "hyq_estimator.log").find("a gap in the joint states"), std::string::npos)
        << d / "logs";
  }
  // the stops did hold the simulator, once each (else they came too early
  // or too late to test anything), and it never gave up on either
  const std::string sim_log = text(b / "logs" / "hyq_sim.log");
  EXPECT_EQ(sim_log.find("going on without it"), std::string::npos) << sim_log;
  // a stop that mattered: the simulator held ("held 0.62 s for ..."); at a
  // low real-time factor (a loaded machine) the recorder's stop may end
  // before it is 0.5 s of robot time behind, so one hold is required
  EXPECT_TRUE(sim_log.find("s for hyq_estimator") != std::string::npos ||
              sim_log.find("s for hyq_recorder") != std::string::npos)
      << sim_log;
  EXPECT_GE(last_counter(b / "trace.mcap", "hyq_sim", "follower_holds"), 1u);
  const auto ea = payloads(a / "trace.mcap", "hyq/estimator/base_state");
  const auto eb = payloads(b / "trace.mcap", "hyq/estimator/base_state");
  ASSERT_GE(ea.size(), static_cast<std::size_t>(990 * duration));
  ASSERT_EQ(ea.size(), eb.size());
  std::size_t differing = 0;
  for (const auto& [stamp, bytes] : ea) {
    const auto it = eb.find(stamp);
    if (it == eb.end() || it->second != bytes) ++differing;
  }
  EXPECT_EQ(differing, 0u) << "of " << ea.size() << " estimates";
  expect_identical(a, b, static_cast<std::size_t>(990 * duration));
  fs::remove(spec);
}

}  // namespace

// A key the scenario runner does not read (a misspelt `mode`, `random_sign`,
// ...) stops it before any process starts, naming the file and the key; it
// would otherwise change the run in silence.
TEST(Scenario, AKeyTheRunnerDoesNotReadStopsItBeforeAnyProcessStarts) {
  const fs::path out = out_dir("badkey");
  fs::create_directories(out);
  const fs::path file = out / "typo.yaml";
  std::ofstream(file) << "extends: " << hyq::runtime::Process::config_path("scenarios/ninja_walk_robust.yaml")
                      << "\nmdoe: realtime\ntimeline:\n  - at_random_s: [1.0, 40.0]\n"
                         "    disturbance: {body: trunk, force: [0.0, 2.0, 0.0], duration_s: 2.0, random_sing: true}\n";
  const int rc = run_scenario(file.string(), out / "run", 1.0, 1);
  EXPECT_EQ(rc, 2);
  std::ifstream in(out.string() + "/run.log");
  std::stringstream log;
  log << in.rdbuf();
  EXPECT_NE(log.str().find("typo.yaml"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("unknown keys"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("'mdoe'"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("'timeline[0].disturbance.random_sing'"), std::string::npos) << log.str();
  EXPECT_FALSE(fs::exists(out / "run" / "logs" / "hyq_sim.log")) << "a process was started";
  fs::remove_all(out);
}
