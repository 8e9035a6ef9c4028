#pragma once
// The robot model of a process, from the URDF its configuration names
// (`urdf`, relative to config/ unless absolute). A malformed or missing URDF
// is a StartupError: the process stops at start with one line naming the
// file. Header-only, for the processes that link hyq_model.
#include <filesystem>
#include <string>

#include "hyq/model/model.hpp"
#include "hyq/runtime/config.hpp"
#include "hyq/runtime/process.hpp"

namespace hyq::runtime {

inline model::Model load_robot_model(const Config& cfg) {
  std::string urdf = cfg.get<std::string>("urdf", "robot/hyq.urdf");
  if (!std::filesystem::path(urdf).is_absolute()) urdf = Process::config_path(urdf);
  try {
    return model::Model::from_urdf_file(urdf);
  } catch (const std::exception& e) {
    throw StartupError(e.what());
  }
}

}  // namespace hyq::runtime
