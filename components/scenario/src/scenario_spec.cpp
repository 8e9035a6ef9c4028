#include "hyq/scenario/scenario_spec.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "hyq/runtime/posture.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/sim/world.hpp"

namespace hyq::scenario {

namespace {

using hyq::runtime::Config;

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

std::set<std::string> read_kinds(const Config& sc, const std::string& world) {
  std::set<std::string> kinds{"stand"};
  if (sc.has("metrics.kinds")) {
    kinds.clear();
    for (const auto& k : sc.get<std::vector<std::string>>("metrics.kinds")) {
      if (k != "stand" && k != "estimator" && k != "balance" && k != "disturbance" && k != "tracking" && k != "walk")
        sc.fail("metrics.kinds",
                "unknown kind '" + k + "' (known: stand, estimator, balance, disturbance, tracking, walk)");
      kinds.insert(k);
    }
  }
  if (kinds.count("walk") && hyq::sim::read_world(world).kind != hyq::sim::WorldParams::Kind::bridge)
    sc.fail("metrics.kinds", "walk needs a bridge world (world: bridge)");
  return kinds;
}

struct Scheduling {
  int nice = 0, rt_priority = 0;
  std::vector<int> cpus;
};

// nice, rt_priority and cpus of `n`, each defaulting to `d`'s.
Scheduling read_scheduling(const Config& n, const Scheduling& d) {
  Scheduling s;
  s.nice = n.get<int>("nice", d.nice);
  s.rt_priority = n.get<int>("rt_priority", d.rt_priority);
  if (n.has("rt_priority") && (s.rt_priority < 1 || s.rt_priority > 99))
    n.fail("rt_priority", "must be a SCHED_FIFO priority in 1..99");
  s.cpus = n.get<std::vector<int>>("cpus", d.cpus);
  for (const int cpu : s.cpus)
    if (cpu < 0 || cpu >= CPU_SETSIZE) n.fail("cpus", "CPU " + std::to_string(cpu) + " out of range");
  return s;
}

// config/scheduling.yaml: each executable's scheduling unless a scenario says otherwise.
std::map<std::string, Scheduling> read_default_scheduling() {
  const Config file = Config::load(hyq::runtime::Process::config_path("scheduling.yaml"));
  std::map<std::string, Scheduling> out;
  for (const auto& entry : file.root()) {
    const std::string executable = entry.first.as<std::string>();
    out[executable] = read_scheduling(file.child(executable), Scheduling{});
  }
  const std::vector<std::string> unused = file.unused_keys();
  if (!unused.empty()) file.fail(unused.front(), "is not a scheduling key (nice, rt_priority, cpus)");
  return out;
}

std::vector<ProcessEntry> read_processes(const Config& sc) {
  const std::map<std::string, Scheduling> defaults = read_default_scheduling();
  std::vector<ProcessEntry> entries;
  const YAML::Node procs = sc.node("processes");
  if (!procs || !procs.IsSequence() || procs.size() == 0) sc.fail("processes", "must be a list of processes");
  for (std::size_t i = 0; i < procs.size(); ++i) {
    const Config n = sc.child("processes[" + std::to_string(i) + "]");
    ProcessEntry e;
    e.executable = n.get<std::string>("executable");
    e.key = n.get<std::string>("name", e.executable);
    if (n.has("config")) e.config = hyq::runtime::Process::config_path(n.get<std::string>("config"));
    const auto d = defaults.find(e.executable);
    const Scheduling s = read_scheduling(n, d == defaults.end() ? Scheduling{} : d->second);
    e.nice = s.nice;
    e.rt_priority = s.rt_priority;
    e.cpus = s.cpus;
    if (n.has("set")) {
      const YAML::Node set = n.get<YAML::Node>("set");
      if (!set.IsMap()) n.fail("set", "must be a mapping");
      for (const auto& kv : set)
        e.sets.push_back(kv.first.as<std::string>() + "=" + hyq::runtime::to_flow_yaml(kv.second));
    }
    entries.push_back(e);
  }
  // The recorder first, so it hears everything; the robot backend last.
  std::stable_sort(entries.begin(), entries.end(), [](const ProcessEntry& a, const ProcessEntry& b) {
    auto rank = [](const ProcessEntry& e) {
      return e.executable == "hyq_recorder" ? 0 : e.executable == "hyq_sim" ? 2 : 1;
    };
    return rank(a) < rank(b);
  });
  bool has_sim = false;
  for (const auto& e : entries) has_sim |= e.executable == "hyq_sim";
  if (!has_sim) sc.fail("processes", "must include the simulator (hyq_sim)");
  return entries;
}

// One push; its time (`at_random_s`) and sign (`random_sign`) may be drawn.
TimelinePush read_disturbance(const Config& sc, const std::string& where, SeedDraws& draws, std::size_t i,
                              std::map<std::string, double>& drawn) {
  const Config ev = sc.child(where);
  const Config d = ev.child("disturbance");
  TimelinePush push;
  push.body = d.get<std::string>("body", "trunk");
  const auto f = d.get_vector("force", 3, {0, 0, 0});
  const auto t = d.get_vector("torque", 3, {0, 0, 0});
  push.force = Eigen::Vector3d(f[0], f[1], f[2]);
  push.torque = Eigen::Vector3d(t[0], t[1], t[2]);
  double at = ev.get<double>("at_s", 0.0);
  if (ev.has("at_random_s")) {
    const auto range = sc.get_vector(where + ".at_random_s", 2);
    if (!(range[1] >= range[0])) sc.fail(where + ".at_random_s", "needs [from, to] with from <= to");
    at = range[0] + (range[1] - range[0]) * draws.uniform();
    drawn["timeline_" + std::to_string(i) + "_at_s"] = at;
  }
  if (d.get<bool>("random_sign", false)) {
    const double sign = draws.uniform() < 0.5 ? -1.0 : 1.0;
    push.force *= sign;
    push.torque *= sign;
    drawn["timeline_" + std::to_string(i) + "_sign"] = sign;
  }
  push.start_ns = to_ns(std::max(at, 1e-9));
  push.duration_ns = to_ns(d.get<double>("duration_s"));
  return push;
}

// A constant push rising level by level (the paper's Fig. 4): one push per level, back to back.
void read_force_ramp(const Config& sc, const std::string& where, ScenarioSpec& spec) {
  const Config ev = sc.child(where);
  const Config r = sc.child(where + ".force_ramp");
  const auto dir = r.get_vector("direction", 3);
  Eigen::Vector3d u(dir[0], dir[1], dir[2]);
  if (!(u.norm() > 0)) r.fail("direction", "must not be zero");
  u.normalize();
  const double at = ev.get<double>("at_s", 0.0);
  const double step = r.get<double>("step_n"), first = r.get<double>("first_n", step);
  const double level_s = r.get<double>("level_s");
  const int levels = r.get<int>("levels");
  if (!(level_s > 0) || levels < 1 || levels > 60) r.fail("levels", "needs level_s > 0 and 1..60 levels");
  for (int k = 0; k < levels; ++k) {
    TimelinePush push;
    push.body = r.get<std::string>("body", "trunk");
    const double f = first + step * k;
    push.force = f * u;
    push.start_ns = to_ns(std::max(at + k * level_s, 1e-9));
    push.duration_ns = to_ns(level_s);
    push.ramp_level = true;
    spec.timeline.push_back(push);
    spec.metrics.force_levels.push_back({f, push.start_ns, push.start_ns + push.duration_ns});
  }
}

void read_timeline(const Config& sc, ScenarioSpec& spec) {
  // Sent ahead with their robot start time, so a lockstep run applies them
  // at the same step every time: the same seed, the same run.
  SeedDraws draws(spec.seed);
  const YAML::Node timeline = sc.node("timeline");
  if (!timeline || !timeline.IsSequence()) return;
  for (std::size_t i = 0; i < timeline.size(); ++i) {
    const std::string where = "timeline[" + std::to_string(i) + "]";
    const Config ev = sc.child(where);
    if (ev.has("disturbance"))
      spec.timeline.push_back(read_disturbance(sc, where, draws, i, spec.drawn));
    else if (ev.has("force_ramp"))
      read_force_ramp(sc, where, spec);
    else
      sc.fail(where, "unknown event (known: disturbance, force_ramp)");
  }
}

}  // namespace

const ProcessEntry* ScenarioSpec::find(const std::string& executable) const {
  for (const auto& e : processes)
    if (e.executable == executable) return &e;
  return nullptr;
}

std::vector<Criterion> read_criteria(const Config& sc, const std::string& mode) {
  std::map<std::string, YAML::Node> pass;
  for (const std::string section : {"pass", "pass_lockstep", "pass_realtime"}) {
    if (!sc.has(section)) continue;
    const YAML::Node n = sc.get<YAML::Node>(section);
    if (!n.IsMap()) sc.fail(section, "must be a mapping of metric: criterion");
    if (section != "pass" && section != "pass_" + mode) continue;
    for (const auto& kv : n) pass[kv.first.as<std::string>()] = kv.second;
  }
  std::vector<Criterion> criteria;
  for (const auto& [key, v] : pass) {
    if (v.IsNull()) continue;
    Criterion c;
    if (v.IsMap()) {
      if (v["max"])
        c = {key, "max", v["max"].as<double>()};
      else if (v["min"])
        c = {key, "min", v["min"].as<double>()};
      else
        sc.fail("pass." + key, "needs max or min");
    } else {
      bool b;
      if (YAML::convert<bool>::decode(v, b))
        c = {key, "equals", b};
      else
        c = {key, "equals", v.as<double>()};
    }
    criteria.push_back(c);
  }
  // what must have happened, whatever the file says
  criteria.push_back({"completed", "equals", true});
  criteria.push_back({"trace_complete", "equals", true});
  criteria.push_back({"processes_exited_cleanly", "equals", true});
  return criteria;
}

ScenarioSpec read_scenario(const Config& sc, const std::string& file_stem, const RunOverrides& overrides) {
  ScenarioSpec s;
  s.name = sc.get<std::string>("name", file_stem);
  // (the file's values are read, and so checked, also when the command line's win)
  const double file_duration = sc.get<double>("duration_s");
  s.duration_s = overrides.duration_s ? *overrides.duration_s : file_duration;
  if (!(s.duration_s > 0)) sc.fail("duration_s", "must be positive");
  s.mode = sc.get<std::string>("mode", "lockstep");
  if (overrides.mode) s.mode = *overrides.mode;
  const std::uint64_t file_seed = sc.get<std::uint64_t>("seed", 1);
  s.seed = overrides.seed ? *overrides.seed : file_seed;
  s.world = sc.get<std::string>("world", "flat");
  s.metrics.kinds = read_kinds(sc, s.world);
  MetricsPlan& m = s.metrics;
  m.settle_s = sc.get<double>("metrics.settle_s", m.settle_s);
  m.fall_height_m = sc.get<double>("metrics.fall_height_m", m.fall_height_m);
  m.steady_s = sc.get<double>("metrics.steady_s", m.steady_s);
  m.fast_ramp_max_s = sc.get<double>("metrics.fast_ramp_max_s", m.fast_ramp_max_s);
  m.lean_window_s = sc.get<double>("metrics.lean_window_s", m.lean_window_s);
  m.balance_settle_s = sc.get<double>("metrics.balance_settle_s", m.balance_settle_s);
  if (sc.has("metrics.target_trunk_height_m"))
    m.target_trunk_height_m = sc.get<double>("metrics.target_trunk_height_m");
  s.plots = sc.get<std::vector<std::string>>("plots", {});
  s.discovery_settle_ms = sc.get<int>("discovery_settle_ms", s.discovery_settle_ms);
  s.criteria = read_criteria(sc, s.mode);
  s.processes = read_processes(sc);
  if (sc.has("initial_posture")) {
    s.initial_posture = sc.get<YAML::Node>("initial_posture");
    const hyq::runtime::Posture posture = hyq::runtime::read_posture(sc, "initial_posture");
    s.initial_q = std::vector<double>(posture.q.data(), posture.q.data() + posture.q.size());
  }
  read_timeline(sc, s);
  return s;
}

}  // namespace hyq::scenario
