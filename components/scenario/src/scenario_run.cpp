#include "scenario_run.hpp"

#include <hyq/msgs/DisturbancePubSubTypes.h>
#include <hyq/msgs/SimControlPubSubTypes.h>
#include <hyq/msgs/StatusPubSubTypes.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "hyq/launcher/process_group.hpp"

namespace hyq::scenario {

namespace {

namespace fs = std::filesystem;
namespace topic = hyq::runtime::topic;
using Clock = std::chrono::steady_clock;

hyq::launcher::ChildSpec child_spec(const ProcessEntry& e, const ScenarioSpec& spec, int domain,
                                    const fs::path& out_dir) {
  const std::string bin = hyq::launcher::bin_dir();
  const bool realtime = spec.mode == "realtime";
  hyq::launcher::ChildSpec c;
  c.name = e.key;
  c.executable = (fs::path(bin) / e.executable).string();
  c.log_path = (out_dir / "logs" / (e.key + ".log")).string();
  // priorities matter only when paced by the wall clock; in lockstep they
  // would only starve the recorder and whatever else shares the machine
  c.nice = realtime ? e.nice : 0;
  c.rt_priority = realtime ? e.rt_priority : 0;
  // CPUs this machine does not have are dropped (the process then runs on
  // the others; on none: anywhere)
  if (realtime)
    for (const int cpu : e.cpus)
      if (cpu < static_cast<int>(std::thread::hardware_concurrency())) c.cpus.push_back(cpu);
  c.args = {"--domain", std::to_string(domain), "--name", e.key};
  // Lockstep: robot time is not the wall clock's, so the profiles without
  // the wall-clock monitors (config/dds/hyq_qos_lockstep.xml says why).
  if (!realtime)
    c.args.insert(c.args.end(), {"--qos-file", hyq::runtime::Process::config_path("dds/hyq_qos_lockstep.xml")});
  if (!e.config.empty()) c.args.insert(c.args.end(), {"--config", e.config});
  for (const auto& s : e.sets) c.args.insert(c.args.end(), {"--set", s});
  if (e.executable == "hyq_sim") {
    c.args.push_back(realtime ? "--realtime" : "--lockstep");
    c.args.insert(c.args.end(), {"--seed", std::to_string(spec.seed), "--world", spec.world});
    c.args.insert(c.args.end(),
                  {"--set", "start_paused=true", "--set", "stop_after_s=" + std::to_string(spec.duration_s)});
    if (spec.initial_posture)
      c.args.insert(c.args.end(), {"--set", "initial_posture=" + hyq::runtime::to_flow_yaml(spec.initial_posture)});
  }
  if (e.executable == "hyq_recorder") c.args.insert(c.args.end(), {"--output", (out_dir / "trace.mcap").string()});
  return c;
}

hyq::msg::Disturbance to_message(const TimelinePush& push) {
  hyq::msg::Disturbance msg;
  msg.body(push.body);
  for (int k = 0; k < 3; ++k) {
    msg.force()[k] = push.force[k];
    msg.torque()[k] = push.torque[k];
  }
  msg.start_ns(push.start_ns);
  msg.duration_ns(push.duration_ns);
  return msg;
}

// The run's DDS side and its processes.
class Run {
 public:
  Run(hyq::runtime::Process& p, const ScenarioSpec& spec, const fs::path& out_dir)
      : p_(p),
        spec_(spec),
        out_dir_(out_dir),
        status_reader_(p.reader_for<hyq::msg::StatusPubSubType>(topic::status)),
        ctl_writer_(p.make_writer<hyq::msg::SimControlPubSubType>(topic::sim_control)),
        dist_writer_(p.make_writer<hyq::msg::DisturbancePubSubType>(topic::disturbance)) {}

  RunOutcome go(bool quiet) {
    for (const ProcessEntry& e : spec_.processes)
      index_[e.key] = group_.start(child_spec(e, spec_, p_.domain(), out_dir_));
    sim_name_ = spec_.find("hyq_sim")->key;
    if (const auto* rec = spec_.find("hyq_recorder")) recorder_name_ = rec->key;
    if (const std::string why = wait_until_up(); !why.empty()) return fail_early(why);
    if (const std::string why = settle_discovery(); !why.empty()) return fail_early(why);
    for (const auto& push : spec_.timeline) {
      hyq::msg::Disturbance msg = to_message(push);
      dist_writer_.write(msg);
    }
    hyq::msg::SimControl resume;
    resume.command(hyq::msg::SIM_RESUME);
    ctl_writer_.write(resume);
    p_.log().info("{}: {} on domain {}, {} s of robot time, seed {}", spec_.name, spec_.mode, p_.domain(),
                  spec_.duration_s, spec_.seed);
    play(quiet);
    stop_all();
    // Each process's last status, sent as it exits, holds its final counters
    // (the 2 Hz ones of the run may be up to 0.5 s of wall time old).
    poll_status();
    out_.statuses = statuses_;
    return out_;
  }

 private:
  void poll_status() {
    hyq::msg::Status s;
    while (status_reader_.take(s)) statuses_[s.name().to_string()] = s;
  }
  std::string any_exited() {
    for (std::size_t i = 0; i < group_.size(); ++i)
      if (!group_.running(i)) return group_.spec(i).name;
    return {};
  }
  RunOutcome fail_early(const std::string& why) {
    p_.log().error("{}", why);
    for (std::size_t i = group_.size(); i-- > 0;) group_.stop(i, std::chrono::seconds(5));
    RunOutcome o;
    o.early_exit = 3;
    return o;
  }
  // Every process has reported, and the simulator hears our writers.
  std::string wait_until_up() {
    const auto start = Clock::now();
    for (;;) {
      poll_status();
      bool all = true;
      for (const auto& [key, i] : index_) all = all && statuses_.count(key);
      if (all && ctl_writer_.matched() >= 1 && dist_writer_.matched() >= 1) return {};
      if (const std::string dead = any_exited(); !dead.empty())
        return dead + " exited at start; see " + (out_dir_ / "logs" / (dead + ".log")).string();
      if (Clock::now() - start > std::chrono::seconds(30)) return "processes did not all come up within 30 s";
      if (p_.stop_requested()) return "interrupted";
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // Endpoint discovery between the processes settles shortly after they are
  // up; on a loaded machine it takes longer. The recorder must hear every
  // writer from the first step: wait at least discovery_settle_ms, then until
  // the recorder's count of matched writers has stood still for 1.5 s (at
  // most 20 s in all).
  std::string settle_discovery() {
    const auto start = Clock::now();
    const auto min_settle = std::chrono::milliseconds(spec_.discovery_settle_ms);
    auto matched = [&]() -> std::int64_t {
      if (recorder_name_.empty() || !statuses_.count(recorder_name_)) return -1;
      const double v = status_counter(statuses_[recorder_name_], "matched_writers");
      return v < 0 ? -1 : static_cast<std::int64_t>(v);
    };
    std::int64_t last = matched();
    auto last_change = Clock::now();
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      poll_status();
      const auto now = Clock::now();
      if (const std::int64_t m = matched(); m != last) {
        last = m;
        last_change = now;
      }
      const bool stable = recorder_name_.empty() || now - last_change >= std::chrono::milliseconds(1500);
      if ((now - start >= min_settle && stable) || now - start > std::chrono::seconds(20)) break;
      if (p_.stop_requested()) return "interrupted";
    }
    if (last >= 0) p_.log().info("recorder matched {} writers", last);
    return {};
  }
  // Progress once a second from the simulator's status; the metrics come
  // from the trace afterwards (no reader of ours on the 1 kHz topics: it
  // would cost the loop a wake-up per step).
  void play(bool quiet) {
    const auto wall_start = Clock::now();
    auto last_print = wall_start;
    while (!p_.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      poll_status();
      const auto& sim_status = statuses_[sim_name_];
      if (sim_status.detail().to_string() == "finished") {
        out_.finished = true;
        break;
      }
      if (const std::string dead = any_exited(); !dead.empty()) {
        out_.failure = dead + " exited during the run";
        break;
      }
      const auto now = Clock::now();
      if (!quiet && now - last_print >= std::chrono::seconds(1)) {
        last_print = now;
        const double wall = std::chrono::duration<double>(now - wall_start).count();
        const double t = sim_status.header().stamp_ns() * 1e-9;
        std::printf("[%s] t = %6.2f / %.1f s   real-time factor %.1f\n", spec_.name.c_str(), t, spec_.duration_s,
                    t / wall);
        std::fflush(stdout);
      }
    }
    out_.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    if (p_.stop_requested()) out_.failure = "interrupted";
    poll_status();
  }
  // The backend first, the recorder last (reverse start order); each must exit 0.
  void stop_all() {
    for (std::size_t i = group_.size(); i-- > 0;) {
      const auto info = group_.stop(i, std::chrono::seconds(15));
      if (info.killed || info.code != 0)
        out_.exit_problems.push_back(group_.spec(i).name +
                                     (info.killed ? " had to be killed" : " exited with " + std::to_string(info.code)));
    }
  }

  hyq::runtime::Process& p_;
  const ScenarioSpec& spec_;
  fs::path out_dir_;
  hyq::runtime::Reader<hyq::msg::StatusPubSubType> status_reader_;
  hyq::runtime::Writer<hyq::msg::SimControlPubSubType> ctl_writer_;
  hyq::runtime::Writer<hyq::msg::DisturbancePubSubType> dist_writer_;
  hyq::launcher::ProcessGroup group_;
  std::map<std::string, std::size_t> index_;
  std::string sim_name_, recorder_name_;
  std::map<std::string, hyq::msg::Status> statuses_;
  RunOutcome out_;
};

}  // namespace

RunOutcome run_scenario_processes(hyq::runtime::Process& p, const ScenarioSpec& spec, const fs::path& out_dir,
                                  bool quiet) {
  Run run(p, spec, out_dir);
  return run.go(quiet);
}

double status_counter(const hyq::msg::Status& s, const std::string& name) {
  for (const auto& c : s.counters())
    if (c.name().to_string() == name) return static_cast<double>(c.value());
  return -1.0;
}

void add_run_metrics(const ScenarioSpec& spec, const RunOutcome& run, double sim_time_s, Metrics& m) {
  const auto sim = run.statuses.find(spec.find("hyq_sim")->key);
  const hyq::msg::Status ss = sim == run.statuses.end() ? hyq::msg::Status{} : sim->second;
  m["sim_steps"] = status_counter(ss, "sim_steps");
  // A complete trace: every state the simulator sent (its first and one per
  // step) and nothing the recorder lost.
  double lost = -1.0;
  if (const auto* rec = spec.find("hyq_recorder")) {
    const auto it = run.statuses.find(rec->key);
    lost = status_counter(it == run.statuses.end() ? hyq::msg::Status{} : it->second, "samples_lost");
  }
  m["recorder_samples_lost"] = lost;
  m["trace_complete"] = lost == 0.0 && std::get<double>(m["sim_steps"]) > 0 &&
                        std::get<double>(m["ground_truth_stamps"]) == std::get<double>(m["sim_steps"]) + 1;
  m["torque_commands_missed"] = status_counter(ss, "torque_commands_missed");
  m["watchdog_trips"] = status_counter(ss, "watchdog_trips");
  m["realtime_overruns"] = status_counter(ss, "realtime_overruns");
  // real-time factor: robot time over the wall time the simulator spent stepping
  const double stepping_wall_s = status_counter(ss, "stepping_wall_ns") / 1e9;
  m["rtf"] = stepping_wall_s > 0 ? sim_time_s / stepping_wall_s : 0.0;
  m["loop_round_trip_median_us"] = status_counter(ss, "round_trip_median_ns") / 1e3;
  m["loop_round_trip_p99_us"] = status_counter(ss, "round_trip_p99_ns") / 1e3;
  std::uint64_t rejected = 0;
  for (const auto& [key, s] : run.statuses)
    for (const auto& c : s.counters())
      if (c.name().to_string().rfind("rejected", 0) == 0) rejected += c.value();
  m["rejected_inputs"] = static_cast<double>(rejected);
  m["processes_exited_cleanly"] = run.exit_problems.empty();
  const double steps = std::get<double>(m["sim_steps"]);
  m["torque_commands_missed_fraction"] = steps > 0 ? std::get<double>(m["torque_commands_missed"]) / steps : 0.0;
}

void write_plots(const ScenarioSpec& spec, const fs::path& out_dir, std::vector<std::string>& written,
                 std::vector<std::string>& problems) {
  const fs::path trace = out_dir / "trace.mcap";
  if (spec.plots.empty() || !fs::exists(trace)) return;
  const std::string plot = (fs::path(hyq::launcher::bin_dir()) / "hyq_plot").string();
  for (const auto& fig : spec.plots) {
    const fs::path png = out_dir / (fig + ".png");
    const fs::path log = out_dir / "logs" / ("plot_" + fig + ".log");
    const std::string cmd = "/usr/bin/python3 '" + plot + "' '" + fig + "' '" + trace.string() + "' '" + png.string() +
                            "' > '" + log.string() + "' 2>&1";
    if (std::system(cmd.c_str()) == 0 && fs::exists(png))
      written.push_back(png.string());
    else
      problems.push_back(fig + ": see " + log.string());
  }
}

}  // namespace hyq::scenario
