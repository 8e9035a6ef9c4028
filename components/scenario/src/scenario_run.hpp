#pragma once
// The scenario runner's run: the processes of a ScenarioSpec started on the
// runner's domain (the recorder first, the simulator last and paused), the
// timeline sent ahead once every process is up and the recorder has heard
// every writer, the simulator resumed, progress shown, and every process
// stopped (the backend first, the recorder last).
#include <hyq/msgs/Status.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hyq/runtime/process.hpp"
#include "hyq/scenario/metrics.hpp"
#include "hyq/scenario/scenario_spec.hpp"

namespace hyq::scenario {

struct RunOutcome {
  int early_exit = 0;     // non-zero: the run never started (the runner's exit status)
  bool finished = false;  // the simulator reached the scenario's duration
  std::string failure;    // empty: none
  double wall_s = 0.0;
  std::vector<std::string> exit_problems;            // processes that did not exit 0
  std::map<std::string, hyq::msg::Status> statuses;  // the last status of each process, by name
};

RunOutcome run_scenario_processes(hyq::runtime::Process& p, const ScenarioSpec& spec,
                                  const std::filesystem::path& out_dir, bool quiet);

// A counter of a process's status; -1 when it has none of that name.
double status_counter(const hyq::msg::Status& s, const std::string& name);
// The figures of the run itself (steps, missed commands, watchdog, the
// trace's completeness, real-time factor, rejected inputs) into m.
void add_run_metrics(const ScenarioSpec& spec, const RunOutcome& run, double sim_time_s, Metrics& m);

// The scenario's plots from the trace (hyq_plot): the PNGs written, and a
// line for each that failed.
void write_plots(const ScenarioSpec& spec, const std::filesystem::path& out_dir, std::vector<std::string>& written,
                 std::vector<std::string>& problems);

}  // namespace hyq::scenario
