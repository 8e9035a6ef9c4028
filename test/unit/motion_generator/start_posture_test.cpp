// The Ninja walk's start posture as config/scenarios/ninja_walk.yaml gives it:
// four feet on the start platform's top, every joint within its limits, and
// the CoM over the line of the walk's first stance pair, so that balancing
// starts with L̇ = 0 (a CoM 3 mm off the line costs the hip a swing that put a
// stance HAA at its stop).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "hyq/motion_generator/line_walk.hpp"
#include "hyq/support_line/chart.hpp"
#include "mg_test_util.hpp"

namespace {

template <int N>
Eigen::Matrix<double, N, 1> vector_of(const YAML::Node& node) {
  EXPECT_EQ(node.size(), static_cast<std::size_t>(N));
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = node[i].as<double>();
  return v;
}

TEST(NinjaWalkStart, FeetOnTheTopJointsWithinLimitsCoMOverTheFirstPairsLine) {
  const YAML::Node scenario = YAML::LoadFile(HYQ_TEST_CONFIG_DIR "/scenarios/ninja_walk.yaml");
  const YAML::Node walk = YAML::LoadFile(HYQ_TEST_CONFIG_DIR "/motion/ninja_walk.yaml")["walk"];
  // the platforms' top, as the simulator builds the bridge world
  const double top_z = YAML::LoadFile(HYQ_TEST_CONFIG_DIR "/world/bridge.yaml")["height"].as<double>();
  ASSERT_EQ(scenario["initial_posture"].as<std::string>(), "bridge_start");
  const YAML::Node posture = YAML::LoadFile(HYQ_TEST_CONFIG_DIR "/robot/postures.yaml")["bridge_start"];
  const Eigen::Vector3d base = vector_of<3>(posture["base_position"]);
  const Eigen::Vector4d wxyz = vector_of<4>(posture["base_orientation"]);
  const hm::JointVector joints = vector_of<12>(posture["q"]);
  const hm::ConfigVector q =
      hm::make_configuration(base, Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]), joints);

  for (int i = 0; i < 12; ++i) {
    EXPECT_GT(joints[i], model().lower_limits()[i]) << "joint " << i;
    EXPECT_LT(joints[i], model().upper_limits()[i]) << "joint " << i;
  }
  hm::Data d(model());
  hm::forward_kinematics(model(), d, q);
  hm::update_frame_placements(model(), d);
  hm::center_of_mass_from_kinematics(model(), d, false);
  // feet centres one foot radius (the URDF's foot sphere) above the top,
  // dropped from at most 1 mm
  const double foot_radius = model().foot_radius(hm::Leg::LF);
  for (int f = 0; f < 4; ++f) {
    EXPECT_GE(d.foot_pos_world[f].z(), top_z + foot_radius - 1e-4) << "foot " << f;
    EXPECT_LE(d.foot_pos_world[f].z(), top_z + foot_radius + 1e-3) << "foot " << f;
  }
  const std::string first = walk["first_pair"].as<std::string>();
  ASSERT_TRUE(first == "RF_LH" || first == "LF_RH") << first;
  const hl::StanceLegs legs = hl::stance_legs(first == "RF_LH" ? hl::StancePair::RF_LH : hl::StancePair::LF_RH);
  const Eigen::Vector2d front = d.foot_pos_world[hm::leg_index(legs.front)].head<2>();
  const Eigen::Vector2d hind = d.foot_pos_world[hm::leg_index(legs.hind)].head<2>();
  const Eigen::Vector2d along = (front - hind).normalized();
  const Eigen::Vector2d across(-along.y(), along.x());
  EXPECT_NEAR(across.dot(d.com.head<2>() - hind), 0.0, 5e-4) << "the CoM's distance to the " << first << " line";
}

}  // namespace
