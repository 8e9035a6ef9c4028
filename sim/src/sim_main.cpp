// hyq_sim: the robot backend in simulation. Publishes joint state, IMU and
// ground truth every 1 ms of robot time and applies the torque command that
// answers them (docs/time.md): in lockstep each step waits for that command
// (deterministic, faster than real time); in real time steps are paced by
// the wall clock. A robot-time watchdog falls back to joint damping when
// commands stop, as a real robot's low-level controller does.
#include <CLI/CLI.hpp>

#include "hyq/runtime/process.hpp"
#include "sim_app.hpp"
#include "sim_setup.hpp"

int main(int argc, char** argv) {
  hyq::sim::SimCommandLine cli;
  return hyq::runtime::run_process(
      "hyq_sim", argc, argv,
      [&](CLI::App& app) {
        auto* ls = app.add_flag("--lockstep", cli.lockstep, "Each step waits for the command answering the last state");
        auto* rt = app.add_flag("--realtime", cli.realtime, "Steps paced at the wall-clock control rate");
        ls->excludes(rt);
        app.add_option("--seed", cli.seed, "Seed of the sensor noise");
        app.add_option("--world", cli.world, "a world of config/world/ (flat, bridge) or a world file");
      },
      [&](hyq::runtime::Process& p) {
        const hyq::sim::SimSetup setup = hyq::sim::read_sim_setup(p.config(), cli);
        const auto backend = hyq::sim::make_backend(p.config(), setup);
        p.reject_unused_config();  // every key is read by now, before any endpoint exists
        hyq::sim::SimApp app(p, setup, *backend);
        return app.run();
      });
}
