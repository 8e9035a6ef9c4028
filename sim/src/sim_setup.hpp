#pragma once
// hyq_sim's configuration (config/sim.yaml and the command line) read into
// the backend's parameters and the process's timing. Every key is read here,
// whatever the mode, so that an unread key is refused at start.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hyq/runtime/config.hpp"
#include "hyq/sim/sim_backend.hpp"

namespace hyq::sim {

struct SimCommandLine {
  bool lockstep = false, realtime = false;
  std::optional<std::uint64_t> seed;
  std::string world;
};

struct SimSetup {
  RobotDescription robot;        // as the URDF gives it
  ModelErrorParams model_error;  // how the simulated robot differs from it
  BackendParams backend;
  Posture initial;
  std::string world;  // its name or file (config/world/)
  std::uint64_t seed = 1;
  bool lockstep = true;
  double lockstep_timeout_s = 0.5;    // wall time for the answer to a state
  double degraded_timeout_s = 0.001;  // ... after a missed one
  double follower_lag_s = 0.5;        // robot time a follower may be behind
  double follower_timeout_s = 5.0;    // wall time without a report: gone
  std::uint64_t stop_after_ns = 0;    // 0: never
  bool start_paused = false;
};

// Reads the configuration; fails (ConfigError naming the file and key, or
// StartupError for the URDF) on a bad value.
SimSetup read_sim_setup(const hyq::runtime::Config& cfg, const SimCommandLine& cli);
// The backend of `setup`, seeded and with its model error applied, at the
// initial posture; fails naming the key a refused parameter came from.
std::unique_ptr<SimBackend> make_backend(const hyq::runtime::Config& cfg, const SimSetup& setup);

}  // namespace hyq::sim
