// The world files (config/world/): what they describe, and a bad one refused
// with one line naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "hyq/runtime/config.hpp"
#include "hyq/sim/world.hpp"

using hyq::runtime::ConfigError;
using hyq::sim::read_world;
using hyq::sim::WorldParams;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& name_or_path) {
  try {
    read_world(name_or_path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(WorldFile, TheShippedWorlds) {
  EXPECT_EQ(read_world("flat").kind, WorldParams::Kind::flat);
  const WorldParams bridge = read_world("bridge");
  EXPECT_EQ(bridge.kind, WorldParams::Kind::bridge);
  // the paper's Fig. 1: a 6 cm wide, 1.5 m long bridge 0.6 m above the pit
  EXPECT_EQ(bridge.bridge_width, 0.06);
  EXPECT_EQ(bridge.bridge_length, 1.5);
  EXPECT_EQ(bridge.height, 0.6);
}

TEST(WorldFile, APathIsReadAsGiven) {
  const std::string path = write_temp("hyq_world_wide.yaml",
                                      "kind: bridge\nheight: 0.5\nbridge_length: 2.0\nbridge_width: 0.1\n"
                                      "bridge_start_x: 0.3\nplatform_length: 1.0\nplatform_width: 1.5\n");
  const WorldParams w = read_world(path);
  EXPECT_EQ(w.bridge_width, 0.1);
  EXPECT_EQ(w.bridge_start_x, 0.3);
  std::filesystem::remove(path);
}

TEST(WorldFile, BadWorldsAreRefusedNamingTheFile) {
  EXPECT_NE(error_of("no_such_world").find("world/no_such_world.yaml"), std::string::npos);
  const std::string unknown = write_temp("hyq_world_unknown.yaml", "kind: flat\nslope: 0.1\n");
  EXPECT_NE(error_of(unknown).find(unknown + ": unknown key 'slope'"), std::string::npos) << error_of(unknown);
  const std::string kind = write_temp("hyq_world_kind.yaml", "kind: stairs\n");
  EXPECT_NE(error_of(kind).find(kind), std::string::npos);
  EXPECT_NE(error_of(kind).find("flat or bridge"), std::string::npos);
  const std::string missing = write_temp("hyq_world_missing.yaml", "kind: bridge\nheight: 0.6\n");
  EXPECT_NE(error_of(missing).find("bridge_length"), std::string::npos) << error_of(missing);
  const std::string negative = write_temp("hyq_world_negative.yaml",
                                          "kind: bridge\nheight: 0.6\nbridge_length: 1.5\nbridge_width: -0.06\n"
                                          "bridge_start_x: 0\nplatform_length: 2\nplatform_width: 2\n");
  EXPECT_NE(error_of(negative).find("> 0"), std::string::npos) << error_of(negative);
  for (const auto& p : {unknown, kind, missing, negative}) std::filesystem::remove(p);
}
