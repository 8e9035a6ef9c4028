#pragma once
// A scenario file (config/scenarios/NAME.yaml) read whole before anything
// runs: the run's settings, the processes, the timeline of pushes (with the
// times and signs the seed draws), the metrics to compute and the pass
// criteria of the run's mode (docs/scenarios.md). A bad key or value stops
// the runner with one line naming the file.
#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hyq/runtime/config.hpp"
#include "hyq/scenario/metrics.hpp"

namespace hyq::scenario {

// What the command line overrides.
struct RunOverrides {
  std::optional<std::string> mode;  // "lockstep" or "realtime"
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;
};

struct ProcessEntry {
  std::string key, executable, config;  // key: the instance name (default: the executable)
  std::vector<std::string> sets;        // KEY=VALUE overrides, flow YAML values
  int nice = 0;
  int rt_priority = 0;
  std::vector<int> cpus;
};

// One push of the timeline, as the simulator is sent it ahead of time.
struct TimelinePush {
  std::string body = "trunk";
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  std::uint64_t start_ns = 0, duration_ns = 0;
  bool ramp_level = false;  // one level of a force ramp
};

struct MetricsPlan {
  std::set<std::string> kinds{"stand"};  // stand, estimator, balance, disturbance, tracking, walk
  double settle_s = 2.0, fall_height_m = 0.3, steady_s = 3.0, fast_ramp_max_s = 1.0, lean_window_s = 0.5,
         balance_settle_s = 3.0;
  std::optional<double> target_trunk_height_m;
  std::vector<ForceLevel> force_levels;  // of a force ramp, for the disturbance metrics
};

struct ScenarioSpec {
  std::string name;
  std::string mode = "lockstep";
  std::uint64_t seed = 1;
  double duration_s = 0.0;
  std::string world = "flat";
  std::vector<ProcessEntry> processes;  // the recorder first, the simulator last
  YAML::Node initial_posture;           // undefined: the simulator's own
  std::optional<std::vector<double>> initial_q;
  std::vector<TimelinePush> timeline;
  std::map<std::string, double> drawn;  // what the seed drew: timeline_I_at_s, timeline_I_sign
  MetricsPlan metrics;
  std::vector<Criterion> criteria;  // `pass` with the mode's `pass_MODE` over it
  std::vector<std::string> plots;
  int discovery_settle_ms = 1000;

  const ProcessEntry* find(const std::string& executable) const;
};

// Reads the scenario; `file_stem` names it when the file does not.
ScenarioSpec read_scenario(const hyq::runtime::Config& sc, const std::string& file_stem, const RunOverrides& overrides);

// The pass criteria of `mode` from the `pass`, `pass_lockstep` and
// `pass_realtime` sections (a null value drops a criterion).
std::vector<Criterion> read_criteria(const hyq::runtime::Config& sc, const std::string& mode);

// Draws of the timeline from a seed: a 64-bit LCG (MMIX constants), the top
// 53 bits, so that no library's distribution decides the numbers.
class SeedDraws {
 public:
  explicit SeedDraws(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull) {}
  double uniform() {
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state_ >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

}  // namespace hyq::scenario
