// hyq_scenario: runs a scenario (config/scenarios/NAME.yaml): starts the
// processes it names on a DDS domain of its own, plays its timeline, shows
// progress, stops every process cleanly, and writes DIR/trace.mcap (by the
// recorder) and DIR/metrics.json. Exit status 0 iff the pass criteria hold
// and every process exited 0.
#include <sched.h>

#include <hyq/msgs/BalancerStatePubSubTypes.h>
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/DisturbancePubSubTypes.h>
#include <hyq/msgs/GroundTruthPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>
#include <hyq/msgs/SimControlPubSubTypes.h>
#include <hyq/msgs/StatusPubSubTypes.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <cstring>
#include <sstream>

#include "hyq/launcher/process_group.hpp"
#include "hyq/mcap/reader.hpp"
#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/scenario/metrics.hpp"
#include "hyq/sim/robot_description.hpp"

namespace {

namespace fs = std::filesystem;
using hyq::runtime::Config;
using hyq::runtime::Process;
using hyq::runtime::StartupError;
namespace topic = hyq::runtime::topic;

struct Options {
  std::string scenario;
  std::string out;
  bool lockstep = false, realtime = false;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  bool quiet = false;
};

struct ProcessEntry {
  std::string key, executable, config;
  std::vector<std::string> sets;
  std::vector<std::string> args;
  int nice = 0;
  int rt_priority = 0;
  std::vector<int> cpus;
};

// Trunk height over flat ground in a posture: the lowest foot's depth below
// the base plus the foot radius (the model's kinematics; the radius from the
// URDF's foot spheres, as the simulator reads them).
double standing_height(const std::string& urdf, const std::vector<double>& q) {
  const auto model = hyq::model::Model::fromUrdfFile(urdf);
  hyq::model::Data data(model);
  const hyq::model::JointVector joints = Eigen::Map<const hyq::model::JointVector>(q.data());
  hyq::model::forwardKinematics(model, data,
                                hyq::model::makeConfiguration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), joints));
  hyq::model::updateFramePlacements(model, data);
  const auto robot = hyq::sim::RobotDescription::from_urdf_file(
      urdf,
      {"lf_haa_joint", "lf_hfe_joint", "lf_kfe_joint", "rf_haa_joint", "rf_hfe_joint", "rf_kfe_joint", "lh_haa_joint",
       "lh_hfe_joint", "lh_kfe_joint", "rh_haa_joint", "rh_hfe_joint", "rh_kfe_joint"},
      {"lf_foot", "rf_foot", "lh_foot", "rh_foot"});
  double lowest = 1e9;
  for (int f = 0; f < 4; ++f) lowest = std::min(lowest, data.foot_pos_world[f].z() - robot.feet[f].radius);
  return -lowest;
}

int run(Process& p, const Options& opt, const std::string& scenario_path) {
  const Config& sc = p.config();
  auto& log = p.log();
  const std::string name = sc.get<std::string>("name", fs::path(scenario_path).stem().string());
  const fs::path out_dir = opt.out.empty() ? fs::path("out") / name : fs::path(opt.out);
  fs::create_directories(out_dir / "logs");
  fs::remove(out_dir / "trace.mcap");
  fs::remove(out_dir / "metrics.json");

  // (the file's values are read, and so checked, also when the command line's win)
  const double file_duration = sc.get<double>("duration_s");
  const double duration = opt.duration ? *opt.duration : file_duration;
  if (!(duration > 0)) sc.fail("duration_s", "must be positive");
  std::string mode = sc.get<std::string>("mode", "lockstep");
  if (opt.lockstep) mode = "lockstep";
  if (opt.realtime) mode = "realtime";
  const std::uint64_t file_seed = sc.get<std::uint64_t>("seed", 1);
  const std::uint64_t seed = opt.seed ? *opt.seed : file_seed;
  const std::string world = sc.get<std::string>("world", "flat");
  // metrics to compute (checked before anything runs)
  std::set<std::string> kinds{"stand"};
  if (sc.has("metrics.kinds")) {
    kinds.clear();
    for (const auto& k : sc.get<std::vector<std::string>>("metrics.kinds")) {
      if (k != "stand" && k != "estimator" && k != "balance" && k != "disturbance" && k != "tracking" &&
          k != "walk")
        sc.fail("metrics.kinds", "unknown kind '" + k + "' (known: stand, estimator, balance, disturbance, tracking, walk)");
      kinds.insert(k);
    }
  }
  if (kinds.count("walk") && world != "bridge") sc.fail("metrics.kinds", "walk needs world: bridge");
  // what is used after the run, read (and so checked) before it
  const double settle_s = sc.get<double>("metrics.settle_s", 2.0);
  const double fall_height_m = sc.get<double>("metrics.fall_height_m", 0.3);
  const double steady_s = sc.get<double>("metrics.steady_s", 3.0);
  const double fast_ramp_max_s = sc.get<double>("metrics.fast_ramp_max_s", 1.0);
  const double lean_window_s = sc.get<double>("metrics.lean_window_s", 0.5);
  const double balance_settle_s = sc.get<double>("metrics.balance_settle_s", 3.0);
  std::optional<double> target_trunk_height_m;
  if (sc.has("metrics.target_trunk_height_m")) target_trunk_height_m = sc.get<double>("metrics.target_trunk_height_m");
  const std::vector<std::string> plots = sc.get<std::vector<std::string>>("plots", {});
  const int discovery_settle_ms = sc.get<int>("discovery_settle_ms", 1000);
  // pass criteria: `pass`, with `pass_lockstep` / `pass_realtime` overriding
  // keys for that mode (a null value drops a criterion)
  std::map<std::string, YAML::Node> pass;
  for (const std::string& section : {std::string("pass"), std::string("pass_lockstep"), std::string("pass_realtime")}) {
    if (!sc.has(section)) continue;
    const YAML::Node n = sc.get<YAML::Node>(section);
    if (!n.IsMap()) sc.fail(section, "must be a mapping of metric: criterion");
    if (section != "pass" && section != "pass_" + mode) continue;
    for (const auto& kv : n) pass[kv.first.as<std::string>()] = kv.second;
  }

  // --- the processes
  std::vector<ProcessEntry> entries;
  const YAML::Node procs = sc.node("processes");
  if (!procs || !procs.IsSequence() || procs.size() == 0) sc.fail("processes", "must be a list of processes");
  for (std::size_t i = 0; i < procs.size(); ++i) {
    const hyq::runtime::Config n = sc.child("processes[" + std::to_string(i) + "]");
    ProcessEntry e;
    e.executable = n.get<std::string>("executable");
    e.key = n.get<std::string>("name", e.executable);
    if (n.has("config")) e.config = Process::config_path(n.get<std::string>("config"));
    e.nice = n.get<int>("nice", 0);
    if (n.has("rt_priority")) {
      e.rt_priority = n.get<int>("rt_priority");
      if (e.rt_priority < 1 || e.rt_priority > 99) n.fail("rt_priority", "must be a SCHED_FIFO priority in 1..99");
    }
    for (const int cpu : n.get<std::vector<int>>("cpus", {})) {
      if (cpu < 0 || cpu >= CPU_SETSIZE) n.fail("cpus", "CPU " + std::to_string(cpu) + " out of range");
      e.cpus.push_back(cpu);
    }
    if (n.has("set")) {
      const YAML::Node set = n.get<YAML::Node>("set");
      if (!set.IsMap()) n.fail("set", "must be a mapping");
      for (const auto& kv : set) e.sets.push_back(kv.first.as<std::string>() + "=" + hyq::runtime::to_flow_yaml(kv.second));
    }
    entries.push_back(e);
  }

  const YAML::Node posture =
      sc.has("initial_posture") ? sc.get<YAML::Node>("initial_posture") : YAML::Node(YAML::NodeType::Undefined);
  // --- the timeline: disturbances are sent ahead with their robot start
  // time, so a lockstep run applies them at the same step every time.
  // An event's time may be drawn from the run's seed (`at_random_s: [from,
  // to]`), and a disturbance's sign too (`random_sign: true`): the same seed,
  // the same run. Drawn with a 64-bit LCG (MMIX constants) and the top 53
  // bits, so no library's distribution decides the numbers.
  std::uint64_t draw_state = seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull;
  auto draw_uniform = [&draw_state]() {
    draw_state = draw_state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(draw_state >> 11) * 0x1.0p-53;
  };
  std::map<std::string, double> drawn;
  std::vector<hyq::scenario::ForceLevel> force_levels;
  std::vector<hyq::msg::Disturbance> timeline_msgs;  // sent once the simulator hears us
  const YAML::Node timeline = sc.node("timeline");
  if (timeline && timeline.IsSequence()) {
    for (std::size_t i = 0; i < timeline.size(); ++i) {
      const std::string where = "timeline[" + std::to_string(i) + "]";
      const hyq::runtime::Config ev = sc.child(where);
      if (ev.has("disturbance")) {
        const hyq::runtime::Config d = ev.child("disturbance");
        hyq::msg::Disturbance msg;
        msg.body(d.get<std::string>("body", "trunk"));
        const auto f = d.get_vector("force", 3, {0, 0, 0});
        const auto t = d.get_vector("torque", 3, {0, 0, 0});
        for (int k = 0; k < 3; ++k) {
          msg.force()[k] = f[k];
          msg.torque()[k] = t[k];
        }
        double at = ev.get<double>("at_s", 0.0);
        if (ev.has("at_random_s")) {
          const auto range = sc.get_vector(where + ".at_random_s", 2);
          if (!(range[1] >= range[0])) sc.fail(where + ".at_random_s", "needs [from, to] with from <= to");
          at = range[0] + (range[1] - range[0]) * draw_uniform();
          drawn["timeline_" + std::to_string(i) + "_at_s"] = at;
        }
        if (d.get<bool>("random_sign", false)) {
          const double sign = draw_uniform() < 0.5 ? -1.0 : 1.0;
          for (int k = 0; k < 3; ++k) {
            msg.force()[k] *= sign;
            msg.torque()[k] *= sign;
          }
          drawn["timeline_" + std::to_string(i) + "_sign"] = sign;
        }
        msg.start_ns(static_cast<std::uint64_t>(std::llround(std::max(at, 1e-9) * 1e9)));
        const double duration_s = d.get<double>("duration_s");
        msg.duration_ns(static_cast<std::uint64_t>(std::llround(duration_s * 1e9)));
        timeline_msgs.push_back(msg);
        log.info("timeline: ({}, {}, {}) N on the {} from t = {:.3f} s for {:.3f} s", msg.force()[0], msg.force()[1],
                 msg.force()[2], msg.body(), at, duration_s);
      } else if (ev.has("force_ramp")) {
        // a constant push rising level by level (the paper's Fig. 4): one
        // disturbance per level, back to back
        const hyq::runtime::Config r = sc.child(where + ".force_ramp");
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
          hyq::msg::Disturbance msg;
          msg.body(r.get<std::string>("body", "trunk"));
          const double f = first + step * k;
          for (int c = 0; c < 3; ++c) {
            msg.force()[c] = f * u[c];
            msg.torque()[c] = 0.0;
          }
          const double start = at + k * level_s;
          msg.start_ns(static_cast<std::uint64_t>(std::llround(std::max(start, 1e-9) * 1e9)));
          msg.duration_ns(static_cast<std::uint64_t>(std::llround(level_s * 1e9)));
          timeline_msgs.push_back(msg);
          force_levels.push_back({f, msg.start_ns(), msg.start_ns() + msg.duration_ns()});
        }
      } else {
        sc.fail(where, "unknown event (known: disturbance, force_ramp)");
      }
    }
  }

  p.reject_unused_config();  // the scenario file: every key is read by now, before any process starts
  const int domain = p.domain();
  const std::string bin = hyq::launcher::bin_dir();
  hyq::launcher::ProcessGroup group;
  std::map<std::string, std::size_t> index;
  std::string sim_name;

  // The recorder first, so it hears everything; the robot backend last.
  std::stable_sort(entries.begin(), entries.end(), [](const ProcessEntry& a, const ProcessEntry& b) {
    auto rank = [](const ProcessEntry& e) { return e.executable == "hyq_recorder" ? 0 : e.executable == "hyq_sim" ? 2 : 1; };
    return rank(a) < rank(b);
  });
  const std::string lockstep_qos = Process::config_path("dds/hyq_qos_lockstep.xml");
  for (const ProcessEntry& e : entries) {
    hyq::launcher::ChildSpec spec;
    spec.name = e.key;
    spec.executable = (fs::path(bin) / e.executable).string();
    spec.log_path = (out_dir / "logs" / (e.key + ".log")).string();
    // priorities matter only when paced by the wall clock; in lockstep they
    // would only starve the recorder and whatever else shares the machine
    spec.nice = mode == "realtime" ? e.nice : 0;
    spec.rt_priority = mode == "realtime" ? e.rt_priority : 0;
    // CPUs this machine does not have are dropped (the process then runs on
    // the others; on none: anywhere)
    if (mode == "realtime")
      for (const int c : e.cpus)
        if (c < static_cast<int>(std::thread::hardware_concurrency())) spec.cpus.push_back(c);
    spec.args = {"--domain", std::to_string(domain), "--name", e.key};
    // Lockstep: robot time is not the wall clock's, so the profiles without
    // the wall-clock monitors (config/dds/hyq_qos_lockstep.xml says why).
    if (mode == "lockstep") spec.args.insert(spec.args.end(), {"--qos-file", lockstep_qos});
    if (!e.config.empty()) spec.args.insert(spec.args.end(), {"--config", e.config});
    for (const auto& s : e.sets) spec.args.insert(spec.args.end(), {"--set", s});
    if (e.executable == "hyq_sim") {
      sim_name = e.key;
      spec.args.push_back(mode == "lockstep" ? "--lockstep" : "--realtime");
      spec.args.insert(spec.args.end(), {"--seed", std::to_string(seed), "--world", world});
      spec.args.insert(spec.args.end(), {"--set", "start_paused=true", "--set",
                                         "stop_after_s=" + std::to_string(duration)});
      if (posture) spec.args.insert(spec.args.end(), {"--set", "initial_posture=" + hyq::runtime::to_flow_yaml(posture)});
    }
    if (e.executable == "hyq_recorder")
      spec.args.insert(spec.args.end(), {"--output", (out_dir / "trace.mcap").string()});
    index[e.key] = group.start(spec);
  }
  if (sim_name.empty()) sc.fail("processes", "must include the simulator (hyq_sim)");

  // --- DDS: status of every process, ground truth, sim control
  hyq::runtime::Reader<hyq::msg::StatusPubSubType> status_reader{p.reader_for<hyq::msg::StatusPubSubType>(topic::status)};
  auto ctl_writer = p.make_writer<hyq::msg::SimControlPubSubType>(topic::sim_control);
  auto dist_writer = p.make_writer<hyq::msg::DisturbancePubSubType>(topic::disturbance);

  std::map<std::string, hyq::msg::Status> last_status;
  auto poll_status = [&] {
    hyq::msg::Status s;
    while (status_reader.take(s)) last_status[s.name().to_string()] = s;
  };
  auto any_exited = [&]() -> std::string {
    for (std::size_t i = 0; i < group.size(); ++i)
      if (!group.running(i)) return group.spec(i).name;
    return {};
  };
  auto fail_early = [&](const std::string& why) {
    log.error("{}", why);
    for (std::size_t i = group.size(); i-- > 0;) group.stop(i, std::chrono::seconds(5));
    return 3;
  };

  // Wait for every process to report, and for the sim to hear our control writer.
  const auto start_wait = std::chrono::steady_clock::now();
  for (;;) {
    poll_status();
    bool all = true;
    for (const auto& [key, i] : index) all = all && last_status.count(key);
    if (all && ctl_writer.matched() >= 1 && dist_writer.matched() >= 1) break;
    if (const std::string dead = any_exited(); !dead.empty())
      return fail_early(dead + " exited at start; see " + (out_dir / "logs" / (dead + ".log")).string());
    if (std::chrono::steady_clock::now() - start_wait > std::chrono::seconds(30))
      return fail_early("processes did not all come up within 30 s");
    if (p.stop_requested()) return fail_early("interrupted");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Endpoint discovery between the processes settles shortly after they are
  // up; on a loaded machine it takes longer. The recorder must hear every
  // writer from the first step: wait at least discovery_settle_ms, then until
  // the recorder's count of matched writers has stood still for 1.5 s (at
  // most 20 s in all).
  {
    std::string recorder_name;
    for (const auto& e : entries)
      if (e.executable == "hyq_recorder") recorder_name = e.key;
    const auto settle_start = std::chrono::steady_clock::now();
    const auto min_settle = std::chrono::milliseconds(discovery_settle_ms);
    auto matched = [&]() -> std::int64_t {
      if (recorder_name.empty() || !last_status.count(recorder_name)) return -1;
      for (const auto& c : last_status[recorder_name].counters())
        if (c.name().to_string() == "matched_writers") return static_cast<std::int64_t>(c.value());
      return -1;
    };
    std::int64_t last = matched();
    auto last_change = std::chrono::steady_clock::now();
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      poll_status();
      const auto now = std::chrono::steady_clock::now();
      if (const std::int64_t m = matched(); m != last) {
        last = m;
        last_change = now;
      }
      const bool stable = recorder_name.empty() || now - last_change >= std::chrono::milliseconds(1500);
      if ((now - settle_start >= min_settle && stable) || now - settle_start > std::chrono::seconds(20)) break;
      if (p.stop_requested()) return fail_early("interrupted");
    }
    if (last >= 0) log.info("recorder matched {} writers", last);
  }

  for (auto& msg : timeline_msgs) dist_writer.write(msg);

  hyq::msg::SimControl resume;
  resume.command(hyq::msg::SIM_RESUME);
  ctl_writer.write(resume);
  const auto wall_start = std::chrono::steady_clock::now();
  log.info("{}: {} on domain {}, {} s of robot time, seed {}", name, mode, domain, duration, seed);

  // --- run: progress once a second from the simulator's status; the
  // metrics come from the trace afterwards (no reader of ours on the 1 kHz
  // topics: it would cost the loop a wake-up per step).
  auto last_print = std::chrono::steady_clock::now();
  bool finished = false;
  std::string failure;
  while (!p.stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    poll_status();
    const auto& sim_status = last_status[sim_name];
    if (sim_status.detail().to_string() == "finished") {
      finished = true;
      break;
    }
    if (const std::string dead = any_exited(); !dead.empty()) {
      failure = dead + " exited during the run";
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (!opt.quiet && now - last_print >= std::chrono::seconds(1)) {
      last_print = now;
      const double wall = std::chrono::duration<double>(now - wall_start).count();
      const double t = sim_status.header().stamp_ns() * 1e-9;
      std::printf("[%s] t = %6.2f / %.1f s   real-time factor %.1f\n", name.c_str(), t, duration, t / wall);
      std::fflush(stdout);
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (p.stop_requested()) failure = "interrupted";
  poll_status();

  // --- stop: the backend first, the recorder last; each must exit 0
  std::vector<std::string> exit_problems;
  std::vector<std::size_t> order;
  for (std::size_t i = group.size(); i-- > 0;) order.push_back(i);  // reverse start order: recorder last
  for (std::size_t i : order) {
    const auto info = group.stop(i, std::chrono::seconds(15));
    if (info.killed || info.code != 0)
      exit_problems.push_back(group.spec(i).name + (info.killed ? " had to be killed" : " exited with " + std::to_string(info.code)));
  }

  // --- metrics, from the ground truth (and the estimates) in the trace
  hyq::scenario::StandMetrics stand(settle_s, fall_height_m);
  hyq::scenario::EstimatorMetrics estimator_metrics(settle_s);
  hyq::scenario::DisturbanceMetrics disturbance_metrics(force_levels, fall_height_m, steady_s);
  hyq::scenario::TrackingMetrics tracking_metrics(fast_ramp_max_s, lean_window_s);
  hyq::scenario::BalanceMetrics balance_metrics(balance_settle_s, fall_height_m);
  // the walk's bridge: the simulator's own world settings
  hyq::scenario::BridgeGeometry bridge;
  if (kinds.count("walk")) {
    for (const ProcessEntry& e : entries) {
      if (e.executable != "hyq_sim" || e.config.empty()) continue;
      hyq::runtime::Config sim_cfg = hyq::runtime::Config::load(e.config);
      for (const auto& assignment : e.sets) sim_cfg.apply_override(assignment);  // as the simulator will see it
      bridge.start_x = sim_cfg.get<double>("world.bridge.start_x");
      bridge.length = sim_cfg.get<double>("world.bridge.length");
      bridge.width = sim_cfg.get<double>("world.bridge.width");
      bridge.height = sim_cfg.get<double>("world.bridge.height");
    }
  }
  hyq::scenario::WalkMetrics walk_metrics(bridge, fall_height_m);
  const fs::path trace = out_dir / "trace.mcap";
  if (!fs::exists(trace)) {
    failure = "no trace was written (the scenario needs hyq_recorder)";
  } else {
    try {
      hyq::mcap::Reader reader(trace.string());
      const auto* ch = reader.find_channel(topic::ground_truth.name);
      if (!ch) throw std::runtime_error(trace.string() + ": no ground truth");
      const auto* ch_est = reader.find_channel(topic::base_state.name);
      if (kinds.count("estimator") && !ch_est) throw std::runtime_error(trace.string() + ": no estimator base state");
      const auto* ch_bal = reader.find_channel(topic::balancer_state.name);
      const auto* ch_mc = reader.find_channel(topic::motion_command.name);
      const auto* ch_js = kinds.count("walk") ? reader.find_channel(topic::joint_state.name) : nullptr;
      if (ch_js) {
        const auto model = hyq::model::Model::fromUrdfFile(Process::config_path("robot/hyq.urdf"));
        hyq::scenario::JointLimits limits;
        for (int i = 0; i < 12; ++i) {
          limits.lower[i] = model.lowerLimits()[i];
          limits.upper[i] = model.upperLimits()[i];
        }
        walk_metrics.set_joint_limits(limits);
      }
      hyq::msg::JointStatePubSubType js_type;
      hyq::msg::JointState js;
      if ((kinds.count("tracking") || kinds.count("walk")) && !ch_mc)
        throw std::runtime_error(trace.string() + ": no motion command");
      hyq::msg::MotionCommandPubSubType mc_type;
      hyq::msg::MotionCommand mc;
      const bool want_bal =
          kinds.count("balance") || kinds.count("disturbance") || kinds.count("tracking") || kinds.count("walk");
      if (want_bal && !ch_bal) throw std::runtime_error(trace.string() + ": no balancer state");
      hyq::msg::BalancerStatePubSubType bal_type;
      hyq::msg::BalancerState bal;
      hyq::msg::GroundTruthPubSubType type;
      hyq::msg::GroundTruth gt;
      hyq::msg::BaseStatePubSubType est_type;
      hyq::msg::BaseState est;
      eprosima::fastrtps::rtps::SerializedPayload_t payload(1 << 16);
      std::set<std::uint16_t> ids{ch->id};
      if (ch_est && kinds.count("estimator")) ids.insert(ch_est->id);
      if (ch_bal && want_bal) ids.insert(ch_bal->id);
      if (ch_mc && (kinds.count("tracking") || kinds.count("walk"))) ids.insert(ch_mc->id);
      if (ch_js) ids.insert(ch_js->id);
      auto v3 = [](const auto& a, int o = 0) { return Eigen::Vector3d(a[o], a[o + 1], a[o + 2]); };
      reader.read_messages(
          [&](const hyq::mcap::MessageView& msg) {
            if (msg.size > payload.max_size) return;
            std::memcpy(payload.data, msg.data, msg.size);
            payload.length = static_cast<std::uint32_t>(msg.size);
            payload.pos = 0;
            if (msg.channel->id == ch->id) {
              if (!type.deserialize(&payload, &gt)) return;
              hyq::scenario::TruthSample s;
              s.stamp_ns = gt.header().stamp_ns();
              s.base_position = v3(gt.base_position());
              const auto& o = gt.base_orientation();
              s.base_orientation = Eigen::Quaterniond(o[0], o[1], o[2], o[3]);
              s.base_linear_velocity = v3(gt.base_linear_velocity());
              s.com_position = v3(gt.com_position());
              for (int f = 0; f < 4; ++f) {
                s.foot_contact[f] = gt.foot_contact()[f];
                s.feet_position[f] = v3(gt.feet_position(), 3 * f);
              }
              s.non_foot_contact = gt.non_foot_contact();
              s.self_contact = gt.self_contact_links() != 0;
              stand.add(s);
              if (kinds.count("estimator")) estimator_metrics.add_truth(s);
              if (kinds.count("balance")) balance_metrics.add_truth(s);
              if (kinds.count("disturbance")) disturbance_metrics.add_truth(s);
              if (kinds.count("walk")) walk_metrics.add_truth(s);
              if (kinds.count("tracking")) tracking_metrics.add_truth(s);
            } else if (ch_bal && msg.channel->id == ch_bal->id) {
              if (!bal_type.deserialize(&payload, &bal)) return;
              hyq::scenario::BalancerSample b;
              b.stamp_ns = bal.header().stamp_ns();
              b.mode = bal.mode();
              b.stance_pair = bal.stance_pair();
              b.L = bal.L();
              b.L_dot = bal.Ld();
              b.y_p = bal.y_p();
              b.y_h = bal.y_h();
              b.y_c = bal.y_c();
              b.com_line_distance = bal.com_line_distance();
              balance_metrics.add_balancer(b);
              disturbance_metrics.add_balancer(b);
              tracking_metrics.add_balancer(b);
              walk_metrics.add_balancer(b);
            } else if (ch_js && msg.channel->id == ch_js->id) {
              if (!js_type.deserialize(&payload, &js)) return;
              hyq::scenario::JointSample j;
              j.stamp_ns = js.header().stamp_ns();
              for (int i = 0; i < 12; ++i) j.q[i] = js.q()[i];
              walk_metrics.add_joints(j);
            } else if (ch_mc && msg.channel->id == ch_mc->id) {
              if (!mc_type.deserialize(&payload, &mc)) return;
              tracking_metrics.add_reference({mc.header().stamp_ns(), mc.y_h_preview()[0],
                                              mc.stance_pair() != hyq::msg::STANCE_NONE && mc.y_h_preview_len() > 0});
              walk_metrics.add_mode({mc.header().stamp_ns(), mc.mode()});
            } else {
              if (!est_type.deserialize(&payload, &est)) return;
              hyq::scenario::EstimateSample e;
              e.stamp_ns = est.header().stamp_ns();
              e.converged = est.converged();
              e.position = v3(est.position());
              const auto& o = est.orientation();
              e.orientation = Eigen::Quaterniond(o[0], o[1], o[2], o[3]);
              e.linear_velocity = v3(est.linear_velocity());
              e.com_position = v3(est.com_position());
              for (int f = 0; f < 4; ++f) e.contact[f] = est.contact()[f];
              e.com_offset_base = v3(est.com_offset());
              e.com_offset_valid = est.com_offset_valid();
              estimator_metrics.add_estimate(e);
            }
          },
          &ids);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  hyq::scenario::Metrics m;
  stand.write(m);
  if (kinds.count("estimator")) estimator_metrics.write(m);
  if (kinds.count("balance")) balance_metrics.write(m);
  if (kinds.count("disturbance")) disturbance_metrics.write(m);
  if (kinds.count("tracking")) tracking_metrics.write(m);
  if (kinds.count("walk")) walk_metrics.write(m);
  const double sim_time = stand.last_stamp_ns() * 1e-9;
  m["scenario"] = name;
  for (const auto& [key, v] : drawn) m[key] = v;
  m["mode"] = mode;
  m["seed"] = static_cast<double>(seed);
  m["sim_time_s"] = sim_time;
  m["wall_time_s"] = wall_s;
  m["completed"] = finished;
  const auto& ss = last_status[sim_name];
  auto counter = [](const hyq::msg::Status& s, const std::string& n) {
    for (const auto& c : s.counters())
      if (c.name().to_string() == n) return static_cast<double>(c.value());
    return -1.0;
  };
  m["sim_steps"] = counter(ss, "sim_steps");
  {
    // A complete trace: every state the simulator sent (its first and one
    // per step) and nothing the recorder lost.
    std::string recorder_name;
    for (const auto& e : entries)
      if (e.executable == "hyq_recorder") recorder_name = e.key;
    const double lost = recorder_name.empty() ? -1.0 : counter(last_status[recorder_name], "samples_lost");
    m["recorder_samples_lost"] = lost;
    m["trace_complete"] = lost == 0.0 && std::get<double>(m["sim_steps"]) > 0 &&
                          std::get<double>(m["ground_truth_stamps"]) == std::get<double>(m["sim_steps"]) + 1;
  }
  m["torque_commands_missed"] = counter(ss, "torque_commands_missed");
  m["watchdog_trips"] = counter(ss, "watchdog_trips");
  m["realtime_overruns"] = counter(ss, "realtime_overruns");
  // real-time factor: robot time over the wall time the simulator spent stepping
  const double stepping_wall_s = counter(ss, "stepping_wall_ns") / 1e9;
  m["rtf"] = stepping_wall_s > 0 ? sim_time / stepping_wall_s : 0.0;
  m["loop_round_trip_median_us"] = counter(ss, "round_trip_median_ns") / 1e3;
  m["loop_round_trip_p99_us"] = counter(ss, "round_trip_p99_ns") / 1e3;
  std::uint64_t rejected = 0;
  for (const auto& [key, s] : last_status)
    for (const auto& c : s.counters())
      if (c.name().to_string().rfind("rejected", 0) == 0) rejected += c.value();
  m["rejected_inputs"] = static_cast<double>(rejected);
  if (target_trunk_height_m) {
    m["target_trunk_height_m"] = *target_trunk_height_m;
  } else if (posture && posture["q"]) {
    m["target_trunk_height_m"] = standing_height(Process::config_path("robot/hyq.urdf"), posture["q"].as<std::vector<double>>());
  }
  if (m.count("target_trunk_height_m"))
    m["trunk_height_error_m"] = std::fabs(std::get<double>(m["trunk_height_mean_m"]) - std::get<double>(m["target_trunk_height_m"]));
  m["processes_exited_cleanly"] = exit_problems.empty();

  // --- plots from the trace (hyq_plot, Debian's python3-matplotlib)
  std::vector<std::string> plots_written, plot_problems;
  if (!plots.empty() && fs::exists(trace)) {
    for (const auto& fig : plots) {
      const fs::path png = out_dir / (fig + ".png");
      const std::string cmd = "/usr/bin/python3 '" + (fs::path(bin) / "hyq_plot").string() + "' '" + fig + "' '" +
                              trace.string() + "' '" + png.string() + "' > '" +
                              (out_dir / "logs" / ("plot_" + fig + ".log")).string() + "' 2>&1";
      if (std::system(cmd.c_str()) == 0 && fs::exists(png)) plots_written.push_back(png.string());
      else plot_problems.push_back(fig + ": see " + (out_dir / "logs" / ("plot_" + fig + ".log")).string());
    }
    m["plots_written"] = static_cast<double>(plots_written.size());
  }

  std::vector<hyq::scenario::Criterion> criteria;
  m["torque_commands_missed_fraction"] =
      std::get<double>(m["sim_steps"]) > 0 ? std::get<double>(m["torque_commands_missed"]) / std::get<double>(m["sim_steps"]) : 0.0;
  {
    for (const auto& [key, v] : pass) {
      if (v.IsNull()) continue;
      hyq::scenario::Criterion c;
      if (v.IsMap()) {
        if (v["max"]) c = {key, "max", v["max"].as<double>()};
        else if (v["min"]) c = {key, "min", v["min"].as<double>()};
        else sc.fail("pass." + key, "needs max or min");
      } else {
        bool b;
        if (YAML::convert<bool>::decode(v, b)) c = {key, "equals", b};
        else c = {key, "equals", v.as<double>()};
      }
      criteria.push_back(c);
    }
  }
  criteria.push_back({"completed", "equals", true});
  criteria.push_back({"trace_complete", "equals", true});
  criteria.push_back({"processes_exited_cleanly", "equals", true});
  const auto verdict = hyq::scenario::evaluate(m, criteria);
  m["passed"] = verdict.pass && failure.empty();
  {
    std::ofstream f(out_dir / "metrics.json");
    f << hyq::scenario::to_json(m);
  }

  std::printf("\n%s — %s, %.1f s of robot time (real-time factor %.1f)\n", name.c_str(), mode.c_str(), sim_time,
              std::get<double>(m["rtf"]));
  for (const auto& [k, v] : m) std::printf("  %-28s %s\n", k.c_str(), hyq::scenario::to_string(v).c_str());
  for (const auto& e : exit_problems) std::printf("  process: %s\n", e.c_str());
  for (const auto& f : plots_written) std::printf("  plot: %s\n", f.c_str());
  for (const auto& f : plot_problems) std::printf("  plot FAILED: %s\n", f.c_str());
  if (!failure.empty()) std::printf("  failure: %s\n", failure.c_str());
  for (const auto& f : verdict.failures) std::printf("  FAILED: %s\n", f.c_str());
  std::printf("  trace: %s\n  metrics: %s\n  %s\n", (out_dir / "trace.mcap").string().c_str(),
              (out_dir / "metrics.json").string().c_str(), std::get<bool>(m["passed"]) ? "PASSED" : "FAILED");
  return std::get<bool>(m["passed"]) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  std::string scenario_path;
  // The scenario file is this process's configuration; a name is looked up
  // in config/scenarios/.
  std::vector<char*> args(argv, argv + argc);
  std::unique_ptr<hyq::launcher::DomainLease> lease;
  std::string domain_arg;
  return hyq::runtime::run_process(
      "hyq_scenario", argc, argv,
      [&](CLI::App& app) {
        app.add_option("scenario", opt.scenario, "Scenario name (config/scenarios/NAME.yaml) or file")->required();
        app.add_option("--out", opt.out, "Output folder (default: out/NAME)");
        auto* ls = app.add_flag("--lockstep", opt.lockstep, "Run in lockstep (deterministic)");
        auto* rt = app.add_flag("--realtime", opt.realtime, "Run paced at wall-clock rate");
        ls->excludes(rt);
        app.add_option("--seed", opt.seed, "Seed of the simulator's noise");
        app.add_option("--duration", opt.duration, "Robot time to run, s (default: the scenario's)");
        app.add_flag("--quiet", opt.quiet, "No progress lines");
        app.callback([&] {
          scenario_path = opt.scenario;
          if (!fs::exists(scenario_path)) scenario_path = Process::config_path("scenarios/" + opt.scenario + ".yaml");
        });
      },
      [&](Process& p) { return run(p, opt, scenario_path); },
      [&](hyq::runtime::CommandLine& cli) {
        // the scenario is the configuration; a domain of its own unless given
        cli.config_path = scenario_path;
        if (cli.domain < 0 && !std::getenv("HYQ_DOMAIN")) {
          lease = std::make_unique<hyq::launcher::DomainLease>();
          cli.domain = lease->domain();
        }
      });
}
