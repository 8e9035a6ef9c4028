// hyq::scenario::read_scenario: a scenario file read whole before anything
// runs (processes, timeline with its seeded draws, criteria per mode).
#include "hyq/scenario/scenario_spec.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using hyq::runtime::Config;
using hyq::runtime::ConfigError;
namespace sc = hyq::scenario;

const char* kBase = R"(
name: test
duration_s: 10
processes:
  - executable: hyq_sim
  - executable: hyq_joint_impedance
  - executable: hyq_recorder
)";

sc::ScenarioSpec read(const std::string& extra, const sc::RunOverrides& o = {}) {
  const Config cfg = Config::from_string(std::string(kBase) + extra, "test.yaml");
  sc::ScenarioSpec s = sc::read_scenario(cfg, "test", o);
  EXPECT_TRUE(cfg.unused_keys().empty());
  return s;
}

TEST(ScenarioSpec, TheRecorderStartsFirstAndTheSimulatorLast) {
  const auto s = read("");
  ASSERT_EQ(s.processes.size(), 3u);
  EXPECT_EQ(s.processes.front().executable, "hyq_recorder");
  EXPECT_EQ(s.processes.back().executable, "hyq_sim");
  EXPECT_EQ(s.mode, "lockstep");
  EXPECT_EQ(s.duration_s, 10.0);
}

TEST(ScenarioSpec, AScenarioWithoutTheSimulatorIsRefused) {
  const Config cfg = Config::from_string("duration_s: 1\nprocesses: [{executable: hyq_recorder}]\n", "x.yaml");
  EXPECT_THROW(sc::read_scenario(cfg, "x", {}), ConfigError);
}

TEST(ScenarioSpec, TheCommandLineOverridesModeSeedAndDuration) {
  sc::RunOverrides o;
  o.mode = "realtime";
  o.seed = 7;
  o.duration_s = 2.5;
  const auto s = read("seed: 3\n", o);
  EXPECT_EQ(s.mode, "realtime");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.duration_s, 2.5);
}

const char* kRandomPush = R"(
timeline:
  - at_random_s: [5, 15]
    disturbance: {body: trunk, force: [0, 2, 0], duration_s: 2, random_sign: true}
)";

TEST(ScenarioSpec, ThePushesTimeAndSignAreTheSeedsDraws) {
  sc::RunOverrides a, b;
  a.seed = 1;
  b.seed = 2;
  const auto s1 = read(kRandomPush, a), again = read(kRandomPush, a), s2 = read(kRandomPush, b);
  ASSERT_EQ(s1.timeline.size(), 1u);
  EXPECT_EQ(s1.timeline[0].start_ns, again.timeline[0].start_ns);
  EXPECT_EQ(s1.timeline[0].force, again.timeline[0].force);
  EXPECT_NE(s1.timeline[0].start_ns, s2.timeline[0].start_ns);
  const double at = s1.drawn.at("timeline_0_at_s");
  EXPECT_GE(at, 5.0);
  EXPECT_LE(at, 15.0);
  EXPECT_EQ(s1.timeline[0].force.y(), 2.0 * s1.drawn.at("timeline_0_sign"));
  EXPECT_EQ(s1.timeline[0].duration_ns, 2'000'000'000u);
}

TEST(ScenarioSpec, AForceRampIsOnePushPerLevelBackToBack) {
  const auto s = read(R"(
timeline:
  - at_s: 10
    force_ramp: {direction: [0, 2, 0], first_n: 2.5, step_n: 2.5, levels: 3, level_s: 10}
)");
  ASSERT_EQ(s.timeline.size(), 3u);
  ASSERT_EQ(s.metrics.force_levels.size(), 3u);
  EXPECT_EQ(s.timeline[2].force, Eigen::Vector3d(0, 7.5, 0));  // the direction normalised
  EXPECT_EQ(s.timeline[1].start_ns, 20'000'000'000u);
  EXPECT_EQ(s.timeline[0].start_ns + s.timeline[0].duration_ns, s.timeline[1].start_ns);
  EXPECT_TRUE(s.timeline[0].ramp_level);
}

TEST(ScenarioSpec, AnUnknownEventOrMetricKindIsRefused) {
  EXPECT_THROW(read("timeline: [{at_s: 1, shove: {}}]\n"), ConfigError);
  EXPECT_THROW(read("metrics: {kinds: [stand, wobble]}\n"), ConfigError);
  EXPECT_THROW(read("metrics: {kinds: [walk]}\n"), ConfigError);  // walk needs the bridge
}

TEST(ScenarioSpec, TheModesCriteriaOverrideThePassSectionAndTheRunsOwnAreAlwaysRequired) {
  const char* criteria = R"(
pass:
  fell: false
  torque_commands_missed: {max: 0}
pass_realtime:
  torque_commands_missed: ~
  watchdog_trips: {max: 0}
)";
  const auto lockstep = read(criteria);
  sc::RunOverrides rt;
  rt.mode = "realtime";
  const auto realtime = read(criteria, rt);
  auto names = [](const sc::ScenarioSpec& s) {
    std::vector<std::string> n;
    for (const auto& c : s.criteria) n.push_back(c.metric);
    return n;
  };
  EXPECT_EQ(names(lockstep), (std::vector<std::string>{"fell", "torque_commands_missed", "completed", "trace_complete",
                                                       "processes_exited_cleanly"}));
  EXPECT_EQ(names(realtime), (std::vector<std::string>{"fell", "watchdog_trips", "completed", "trace_complete",
                                                       "processes_exited_cleanly"}));
}

TEST(ScenarioSpec, SeedDrawsAreUniformInTheUnitInterval) {
  sc::SeedDraws d(42);
  double sum = 0;
  for (int i = 0; i < 10000; ++i) {
    const double u = d.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

}  // namespace
