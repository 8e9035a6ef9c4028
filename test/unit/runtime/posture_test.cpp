// Named postures (config/robot/postures.yaml): the shipped ones, a posture
// given in place, and bad names or files refused naming the file and the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "hyq/model/configuration.hpp"
#include "hyq/runtime/config.hpp"
#include "hyq/runtime/posture.hpp"

using hyq::runtime::Config;
using hyq::runtime::ConfigError;

namespace {

Config yaml(const std::string& text) { return Config::from_string(text, "test.yaml"); }

std::string error_of(const Config& cfg, const std::string& key) {
  try {
    hyq::runtime::read_posture(cfg, key);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Posture, TheShippedHomeIsTheModelsHome) {
  const auto home = hyq::runtime::read_posture(yaml("p: home\n"), "p");
  EXPECT_EQ(home.q, hyq::model::home_joint_positions());
  EXPECT_GT(home.base_position.z(), 0.5);
  EXPECT_EQ(hyq::runtime::read_joint_posture(yaml("p: home\n"), "p"), hyq::model::home_joint_positions());
  const auto names = hyq::runtime::posture_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "bridge_start"), names.end());
}

TEST(Posture, GivenInPlace) {
  const Config cfg = yaml(
      "p: {base_position: [1, 2, 3], base_orientation: [0, 0, 0, 2], q: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]}\n"
      "j: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]\n");
  const auto p = hyq::runtime::read_posture(cfg, "p");
  EXPECT_EQ(p.base_position, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(p.base_orientation.z(), 1.0, 1e-15);  // normalised
  EXPECT_EQ(p.q[11], 12.0);
  EXPECT_EQ(hyq::runtime::read_joint_posture(cfg, "j")[0], 1.0);
  EXPECT_TRUE(cfg.unused_keys().empty());
}

TEST(Posture, ANamedPostureWithAFieldReplaced) {
  const auto p = hyq::runtime::read_posture(yaml("p: {name: home, base_position: [0, 0, 20]}\n"), "p");
  EXPECT_EQ(p.base_position, Eigen::Vector3d(0, 0, 20));
  EXPECT_EQ(p.q, hyq::model::home_joint_positions());
}

TEST(Posture, AnUnknownNameIsRefusedWithTheKnownOnes) {
  const std::string e = error_of(yaml("initial_posture: crouch\n"), "initial_posture");
  EXPECT_NE(e.find("test.yaml: key 'initial_posture'"), std::string::npos) << e;
  EXPECT_NE(e.find("'crouch'"), std::string::npos) << e;
  EXPECT_NE(e.find("robot/postures.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("home"), std::string::npos) << e;
  EXPECT_NE(error_of(yaml("p: {base_position: [0, 0, 1], q: [1, 2]}\n"), "p").find("12 numbers"), std::string::npos);
}

TEST(Posture, AMisspeltKeyInThePosturesFileIsRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "hyq_posture_test";
  std::filesystem::create_directories(dir / "robot");
  std::ofstream(dir / "robot" / "postures.yaml")
      << "crouch:\n  base_position: [0, 0, 0.4]\n  base_orientaton: [1, 0, 0, 0]\n"
         "  q: [0, 1, -2, 0, 1, -2, 0, -1, 2, 0, -1, 2]\n";
  const char* previous = std::getenv("HYQ_CONFIG_DIR");
  const std::string saved = previous ? previous : "";
  setenv("HYQ_CONFIG_DIR", dir.c_str(), 1);
  const std::string e = error_of(yaml("p: crouch\n"), "p");
  if (previous)
    setenv("HYQ_CONFIG_DIR", saved.c_str(), 1);
  else
    unsetenv("HYQ_CONFIG_DIR");
  std::filesystem::remove_all(dir);
  EXPECT_NE(e.find("postures.yaml: key 'crouch.base_orientaton'"), std::string::npos) << e;
}
