// hyq_scenario: runs a scenario (config/scenarios/NAME.yaml): starts the
// processes it names on a DDS domain of its own, plays its timeline, shows
// progress, stops every process cleanly, and writes DIR/trace.mcap (by the
// recorder) and DIR/metrics.json. Exit status 0 iff the pass criteria hold
// and every process exited 0 (docs/scenarios.md).
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "hyq/launcher/process_group.hpp"
#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/scenario/scenario_spec.hpp"
#include "hyq/scenario/trace_metrics.hpp"
#include "hyq/sim/world.hpp"
#include "scenario_run.hpp"

namespace {

namespace fs = std::filesystem;
namespace sc = hyq::scenario;
using hyq::runtime::Process;

struct Options {
  std::string scenario;
  std::string out;
  bool lockstep = false, realtime = false;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  bool quiet = false;
};

// Trunk height over flat ground in a posture: the lowest foot's depth below
// the base plus the foot radius (the model's kinematics; the radius from the
// URDF's foot spheres, as the simulator reads them).
double standing_height(const std::string& urdf, const std::vector<double>& q) {
  const auto model = hyq::model::Model::from_urdf_file(urdf);
  hyq::model::Data data(model);
  const hyq::model::JointVector joints = Eigen::Map<const hyq::model::JointVector>(q.data());
  hyq::model::forward_kinematics(
      model, data, hyq::model::make_configuration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), joints));
  hyq::model::update_frame_placements(model, data);
  double lowest = 1e9;
  for (hyq::model::Leg leg : hyq::model::kAllLegs)
    lowest = std::min(lowest, data.foot_pos_world[hyq::model::leg_index(leg)].z() - model.foot_radius(leg));
  return -lowest;
}

// The walk's bridge: the world file the simulator is given (--world), and
// the feet of the URDF.
sc::BridgeGeometry bridge_of(const sc::ScenarioSpec& spec, const std::string& urdf) {
  sc::BridgeGeometry bridge;
  if (!spec.metrics.kinds.count("walk")) return bridge;
  const hyq::sim::WorldParams world = hyq::sim::read_world(spec.world);
  bridge.start_x = world.bridge_start_x;
  bridge.length = world.bridge_length;
  bridge.width = world.bridge_width;
  bridge.height = world.height;
  bridge.foot_radius = hyq::model::Model::from_urdf_file(urdf).foot_radius(hyq::model::Leg::LF);
  return bridge;
}

std::optional<sc::JointLimits> joint_limits(const sc::ScenarioSpec& spec, const std::string& urdf) {
  if (!spec.metrics.kinds.count("walk")) return std::nullopt;
  const auto model = hyq::model::Model::from_urdf_file(urdf);
  sc::JointLimits limits;
  for (int i = 0; i < 12; ++i) {
    limits.lower[i] = model.lower_limits()[i];
    limits.upper[i] = model.upper_limits()[i];
  }
  return limits;
}

int run(Process& p, const Options& opt, const std::string& scenario_path) {
  sc::RunOverrides overrides;
  if (opt.lockstep) overrides.mode = "lockstep";
  if (opt.realtime) overrides.mode = "realtime";
  overrides.seed = opt.seed;
  overrides.duration_s = opt.duration;
  const sc::ScenarioSpec spec = sc::read_scenario(p.config(), fs::path(scenario_path).stem().string(), overrides);
  p.reject_unused_config();  // the scenario file: every key is read by now, before any process starts
  const fs::path out_dir = opt.out.empty() ? fs::path("out") / spec.name : fs::path(opt.out);
  fs::create_directories(out_dir / "logs");
  fs::remove(out_dir / "trace.mcap");
  fs::remove(out_dir / "metrics.json");
  for (const auto& push : spec.timeline)
    if (!push.ramp_level)
      p.log().info("timeline: ({}, {}, {}) N on the {} from t = {:.3f} s for {:.3f} s", push.force.x(), push.force.y(),
                   push.force.z(), push.body, push.start_ns * 1e-9, push.duration_ns * 1e-9);

  const sc::RunOutcome outcome = sc::run_scenario_processes(p, spec, out_dir, opt.quiet);
  if (outcome.early_exit) return outcome.early_exit;
  std::string failure = outcome.failure;

  // --- metrics, from the ground truth (and the estimates) in the trace
  const std::string urdf = Process::config_path("robot/hyq.urdf");
  sc::TraceMetrics trace_metrics(spec.metrics, bridge_of(spec, urdf), joint_limits(spec, urdf));
  const fs::path trace = out_dir / "trace.mcap";
  if (!fs::exists(trace)) {
    failure = "no trace was written (the scenario needs hyq_recorder)";
  } else {
    try {
      trace_metrics.read(trace.string());
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  sc::Metrics m;
  trace_metrics.write(m);
  const double sim_time = trace_metrics.last_stamp_ns() * 1e-9;
  // A pass needs the whole run in the trace: ground truth up to the run's end
  // (a trace that lost its end would measure only what it kept).
  if (failure.empty() && outcome.finished && sim_time < spec.duration_s - 0.01)
    failure = fmt::format("the trace's ground truth ends at {:.3f} s of the run's {:.3f} s", sim_time, spec.duration_s);
  m["scenario"] = spec.name;
  for (const auto& [key, v] : spec.drawn) m[key] = v;
  m["mode"] = spec.mode;
  m["seed"] = static_cast<double>(spec.seed);
  m["sim_time_s"] = sim_time;
  m["wall_time_s"] = outcome.wall_s;
  m["completed"] = outcome.finished;
  sc::add_run_metrics(spec, outcome, sim_time, m);
  if (spec.metrics.target_trunk_height_m)
    m["target_trunk_height_m"] = *spec.metrics.target_trunk_height_m;
  else if (spec.initial_q)
    m["target_trunk_height_m"] = standing_height(urdf, *spec.initial_q);
  if (m.count("target_trunk_height_m"))
    m["trunk_height_error_m"] =
        std::fabs(std::get<double>(m["trunk_height_mean_m"]) - std::get<double>(m["target_trunk_height_m"]));
  std::vector<std::string> plots_written, plot_problems;
  sc::write_plots(spec, out_dir, plots_written, plot_problems);
  if (!spec.plots.empty() && fs::exists(trace)) m["plots_written"] = static_cast<double>(plots_written.size());

  const auto verdict = sc::evaluate(m, spec.criteria);
  m["passed"] = verdict.pass && failure.empty();
  std::ofstream(out_dir / "metrics.json") << sc::to_json(m);

  std::printf("\n%s — %s, %.1f s of robot time (real-time factor %.1f)\n", spec.name.c_str(), spec.mode.c_str(),
              sim_time, std::get<double>(m["rtf"]));
  for (const auto& [k, v] : m) std::printf("  %-28s %s\n", k.c_str(), sc::to_string(v).c_str());
  for (const auto& e : outcome.exit_problems) std::printf("  process: %s\n", e.c_str());
  for (const auto& f : plots_written) std::printf("  plot: %s\n", f.c_str());
  for (const auto& f : plot_problems) std::printf("  plot FAILED: %s\n", f.c_str());
  if (!failure.empty()) std::printf("  failure: %s\n", failure.c_str());
  for (const auto& f : verdict.failures) std::printf("  FAILED: %s\n", f.c_str());
  std::printf("  trace: %s\n  metrics: %s\n  %s\n", trace.string().c_str(), (out_dir / "metrics.json").string().c_str(),
              std::get<bool>(m["passed"]) ? "PASSED" : "FAILED");
  return std::get<bool>(m["passed"]) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  std::string scenario_path;
  std::unique_ptr<hyq::launcher::DomainLease> lease;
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
        // The scenario file is this process's configuration; a name is looked up in config/scenarios/.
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
