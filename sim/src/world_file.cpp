#include <filesystem>

#include "hyq/runtime/config.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/sim/world.hpp"

namespace hyq::sim {

using hyq::runtime::Config;
using hyq::runtime::ConfigError;

std::string world_file(const std::string& name_or_path) {
  const bool is_path =
      name_or_path.find('/') != std::string::npos || std::filesystem::path(name_or_path).extension() == ".yaml";
  const std::string relative = is_path ? name_or_path : "world/" + name_or_path + ".yaml";
  if (std::filesystem::path(relative).is_absolute()) return relative;
  return hyq::runtime::Process::config_path(relative);
}

WorldParams read_world(const std::string& name_or_path) {
  if (name_or_path.empty()) throw ConfigError("world: no world named");
  const std::string path = world_file(name_or_path);
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": no such world file (world '" + name_or_path + "')");
  const Config cfg = Config::load(path);
  WorldParams w;
  const std::string kind = cfg.get<std::string>("kind");
  if (kind == "bridge") {
    w.kind = WorldParams::Kind::bridge;
    w.height = cfg.get<double>("height");
    w.bridge_length = cfg.get<double>("bridge_length");
    w.bridge_width = cfg.get<double>("bridge_width");
    w.bridge_start_x = cfg.get<double>("bridge_start_x");
    w.platform_length = cfg.get<double>("platform_length");
    w.platform_width = cfg.get<double>("platform_width");
    if (!(w.height > 0 && w.bridge_length > 0 && w.bridge_width > 0 && w.platform_length > 0 && w.platform_width > 0))
      cfg.fail("height", "the bridge world's sizes must all be > 0");
  } else if (kind != "flat") {
    cfg.fail("kind", "must be flat or bridge");
  }
  const std::vector<std::string> unused = cfg.unused_keys();
  if (!unused.empty()) throw ConfigError(path + ": unknown key '" + unused.front() + "' for a " + kind + " world");
  return w;
}

}  // namespace hyq::sim
