// The support line, the chart q(y) <-> y and the walk's modes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <string>

#include "hyq/model/configuration.hpp"
#include "hyq/model/data.hpp"
#include "hyq/model/kinematics.hpp"
#include "hyq/support_line/chart.hpp"
#include "hyq/support_line/motion_mode.hpp"

namespace hl = hyq::support_line;
namespace hm = hyq::model;

namespace {

const hm::Model& hyq_model() {
  static const hm::Model model = hm::Model::from_urdf_file(HYQ_TEST_URDF);
  return model;
}

/// HyQ in its home posture, the trunk tilted and turned a little, and the
/// support line of its stance feet there.
struct Stance {
  hm::ConfigVector q;
  hl::SupportLine line;
};

Stance stance_of(hl::StancePair pair) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  Stance s;
  const Eigen::Quaterniond R(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitY()));
  s.q = hm::make_configuration(Eigen::Vector3d(0.2, -0.1, 0.6), R, hm::home_joint_positions());
  hm::forward_kinematics(m, d, s.q);
  hm::update_frame_placements(m, d);
  const hl::StanceLegs legs = hl::stance_legs(pair);
  s.line =
      hl::make_support_line(d.foot_pos_world[hm::leg_index(legs.front)], d.foot_pos_world[hm::leg_index(legs.hind)]);
  return s;
}

}  // namespace

TEST(SupportLine, FrameIsRightHandedFromTheHindToTheFrontFoot) {
  const hl::SupportLine l = hl::make_support_line(Eigen::Vector3d(0.4, -0.2, 0.0), Eigen::Vector3d(-0.4, 0.2, 0.0));
  ASSERT_TRUE(l.valid);
  EXPECT_NEAR(l.length, std::hypot(0.8, 0.4), 1e-12);
  EXPECT_LT((l.a - Eigen::Vector3d(0.8, -0.4, 0.0).normalized()).norm(), 1e-12);
  EXPECT_NEAR(l.n.z(), 0.0, 1e-12);                 // n is horizontal
  EXPECT_GT(l.n.y(), 0.0);                          // to the left of a forward line
  EXPECT_LT((l.a.cross(l.n) - l.z).norm(), 1e-12);  // z_v = a x n
  EXPECT_NEAR(l.R_v.determinant(), 1.0, 1e-12);
  EXPECT_LT(l.pivot.norm(), 1e-12);
}

TEST(SupportLine, CoincidentOrVerticalFeetGiveNoLine) {
  EXPECT_FALSE(hl::make_support_line(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)).valid);
  EXPECT_FALSE(hl::make_support_line(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 0)).valid);
}

TEST(SupportLine, ChartRoundTripForBothPairs) {
  for (hl::StancePair pair : {hl::StancePair::RF_LH, hl::StancePair::LF_RH}) {
    const Stance s = stance_of(pair);
    ASSERT_TRUE(s.line.valid);
    const hl::VirtualVector y = hl::virtual_coordinates(s.line, pair, s.q);
    EXPECT_EQ(y[hl::kY0], 0.0);
    EXPECT_GT(y[hl::kYm + hl::kMl], 0.3);  // the trunk is above the line
    hm::ConfigVector q2;
    ASSERT_EQ(hl::configuration_from_virtual(hyq_model(), s.line, pair, y, s.q.tail<hm::kNumJoints>(), q2),
              hm::IkStatus::Ok);
    EXPECT_LT((q2.head<3>() - s.q.head<3>()).norm(), 1e-10) << hl::to_string(pair);
    EXPECT_LT(hm::base_quaternion(q2).angularDistance(hm::base_quaternion(s.q)), 1e-10);
    EXPECT_LT((q2.tail<hm::kNumJoints>() - s.q.tail<hm::kNumJoints>()).norm(), 1e-9);
  }
}

TEST(SupportLine, PivotRotationTiltsTheWholeRobotAboutTheLine) {
  // y_p alone: the trunk origin keeps its distance l from the line and its
  // position s along it; the stance feet stay where they are.
  const hl::StancePair pair = hl::StancePair::RF_LH;
  const Stance s = stance_of(pair);
  hl::VirtualVector y = hl::virtual_coordinates(s.line, pair, s.q);
  Eigen::Matrix3d R0, R1;
  Eigen::Vector3d o0, o1;
  hl::trunk_pose_from_virtual(s.line, y, R0, o0);
  y[hl::kYp] += 0.1;
  hl::trunk_pose_from_virtual(s.line, y, R1, o1);
  const auto along = [&](const Eigen::Vector3d& o) { return s.line.a.dot(o - s.line.pivot); };
  const auto across = [&](const Eigen::Vector3d& o) {
    const Eigen::Vector3d r = o - s.line.pivot;
    return (r - s.line.a.dot(r) * s.line.a).norm();
  };
  EXPECT_NEAR(along(o1), along(o0), 1e-12);
  EXPECT_NEAR(across(o1), across(o0), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(R0.transpose() * R1).angle(), 0.1, 1e-12);
  // positive y_p: the top of the robot moves to its right (towards -n)
  EXPECT_LT(s.line.n.dot(o1 - o0), 0.0);
}

TEST(StancePair, LegsAndSets) {
  const hl::StanceLegs rf_lh = hl::stance_legs(hl::StancePair::RF_LH);
  EXPECT_EQ(rf_lh.front, hm::Leg::RF);
  EXPECT_EQ(rf_lh.hind, hm::Leg::LH);
  EXPECT_EQ(rf_lh.swing[0], hm::Leg::LF);
  EXPECT_EQ(rf_lh.swing[1], hm::Leg::RH);
  const hm::StanceSet set = hl::stance_set(hl::StancePair::LF_RH);
  EXPECT_TRUE(set[0] && set[3] && !set[1] && !set[2]);
  EXPECT_STREQ(hl::to_string(hl::StancePair::LF_RH), "LF_RH");
}

TEST(MotionMode, ShortNamesAreThePapersAndDistinct) {
  std::set<std::string> names;
  for (int v = 0; v < hl::kNumMotionModes; ++v) {
    hl::MotionMode m;
    ASSERT_TRUE(hl::motion_mode_from_value(v, m));
    EXPECT_EQ(static_cast<int>(m), v);
    names.insert(hl::short_name(m));
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(hl::kNumMotionModes));
  EXPECT_STREQ(hl::short_name(hl::MotionMode::MoveAlongLine23), "MAL23");
  hl::MotionMode untouched = hl::MotionMode::Balance;
  EXPECT_FALSE(hl::motion_mode_from_value(hl::kNumMotionModes, untouched));
  EXPECT_FALSE(hl::motion_mode_from_value(-1, untouched));
  EXPECT_EQ(untouched, hl::MotionMode::Balance);
}

TEST(MotionMode, TheWalksSequenceAndItsStancePairs) {
  using MM = hl::MotionMode;
  int in_sequence = 0, touch_downs = 0, moving = 0;
  for (int v = 0; v < hl::kNumMotionModes; ++v) {
    const MM m = static_cast<MM>(v);
    in_sequence += hl::in_walk_sequence(m);
    touch_downs += hl::is_touch_down(m);
    moving += hl::is_moving(m);
  }
  EXPECT_EQ(in_sequence, 8);
  EXPECT_EQ(touch_downs, 2);
  EXPECT_EQ(moving, 4);
  EXPECT_FALSE(hl::in_walk_sequence(MM::FullStance));
  EXPECT_FALSE(hl::in_walk_sequence(MM::Balance));
  // "14" lifts LF and RH: it stands on RF-LH, and moves along the 23 line
  EXPECT_EQ(hl::stance_pair(MM::LiftOff14), hl::StancePair::RF_LH);
  EXPECT_EQ(hl::stance_pair(MM::MoveAlongLine23), hl::StancePair::RF_LH);
  EXPECT_EQ(hl::stance_pair(MM::TouchDown14), hl::StancePair::RF_LH);
  EXPECT_EQ(hl::stance_pair(MM::LiftOff23), hl::StancePair::LF_RH);
  EXPECT_EQ(hl::stance_pair(MM::TouchDown23), hl::StancePair::LF_RH);
}
