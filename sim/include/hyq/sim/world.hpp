#pragma once
// The world HyQ stands in, as one file describes it (config/world/NAME.yaml):
// the simulator builds it, the scenario runner measures the walk against it.
#include <string>

namespace hyq::sim {

struct WorldParams {
  enum class Kind { flat, bridge } kind = Kind::flat;
  // bridge world (paper, Fig. 1): start platform, bridge over a pit, far platform;
  // platform tops and bridge top at `height`; the pit floor at z = 0.
  double height = 0.6;
  double bridge_length = 1.5;
  double bridge_width = 0.06;
  double bridge_start_x = 0.0;  // x of the bridge's start edge
  double platform_length = 2.0;
  double platform_width = 2.0;
};

/// The world file of `name_or_path`: a name ("flat", "bridge") is
/// config/world/NAME.yaml; anything with a '/' or ending in ".yaml" is a path
/// (relative to config/). Throws hyq::runtime::ConfigError naming the file on
/// a missing file, a bad value or a key it does not know.
WorldParams read_world(const std::string& name_or_path);
/// The file read_world(name_or_path) reads.
std::string world_file(const std::string& name_or_path);

}  // namespace hyq::sim
