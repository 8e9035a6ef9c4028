// The motion generator's phases: timing, the latched motion coordinates, the
// swing feet's lift, the y_h reference and its preview, and bad phase lists.
#include <gtest/gtest.h>

#include "hyq/motion_generator/motion_generator.hpp"
#include "mg_test_util.hpp"

namespace {

// HyQ standing in its home posture with the base at 0.6 m.
mg::MotionInput standing(double t) {
  hm::JointVector q;
  q << -0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5;
  mg::MotionInput in;
  in.t_s = t;
  in.q = hm::make_configuration(Eigen::Vector3d(0, 0, 0.6), Eigen::Quaterniond::Identity(), q);
  hm::Data d(model());
  hm::forward_kinematics(model(), d, in.q);
  hm::update_frame_placements(model(), d);
  in.feet_world = d.foot_pos_world;
  return in;
}

std::vector<mg::Phase> lift_balance_down() {
  std::vector<mg::Phase> p(5);
  p[0].kind = mg::PhaseKind::FullStance;
  p[0].duration_s = 1.0;
  p[1].kind = mg::PhaseKind::LiftOff;
  p[1].duration_s = 1.0;
  p[1].swing_lift_m = 0.1;
  p[2].kind = mg::PhaseKind::Balance;
  p[2].duration_s = 4.0;
  p[2].y_h = {{1.0, 0.0}, {2.0, 0.1}};
  p[3].kind = mg::PhaseKind::TouchDown;
  p[3].duration_s = 1.0;
  p[4].kind = mg::PhaseKind::FullStance;
  p[4].duration_s = 1.0;
  return p;
}

TEST(MotionGenerator, PhasesFollowTheirDurations) {
  mg::MotionGenerator gen(model(), lift_balance_down(), {});
  EXPECT_EQ(gen.step(standing(10.0)).kind, mg::PhaseKind::FullStance);
  EXPECT_FALSE(gen.step(standing(10.5)).balancing);
  const auto& lift = gen.step(standing(11.0));
  EXPECT_EQ(lift.kind, mg::PhaseKind::LiftOff);
  EXPECT_TRUE(lift.balancing);
  EXPECT_EQ(lift.paper_mode, hl::MotionMode::LiftOff14);  // lifts LF and RH, stance RF-LH
  EXPECT_EQ(gen.step(standing(12.5)).kind, mg::PhaseKind::Balance);
  EXPECT_EQ(gen.step(standing(12.5)).paper_mode, hl::MotionMode::Balance);
  EXPECT_EQ(gen.step(standing(16.2)).kind, mg::PhaseKind::TouchDown);
  EXPECT_EQ(gen.step(standing(16.2)).paper_mode, hl::MotionMode::TouchDown14);
  EXPECT_FALSE(gen.step(standing(17.5)).finished);
  EXPECT_TRUE(gen.step(standing(18.1)).finished);
}

TEST(MotionGenerator, LiftOffLatchesThePostureAndRaisesTheSwingFeet) {
  mg::MotionGenerator gen(model(), lift_balance_down(), {});
  gen.step(standing(0.0));
  const auto in = standing(1.0);
  const hl::VirtualVector y0 =
      hl::virtual_coordinates(hl::make_support_line(in.feet_world[1], in.feet_world[2]), hl::StancePair::RF_LH, in.q);
  const auto start = gen.step(in);
  EXPECT_LT((start.y_m_ref - y0.tail<hl::kNumMotion>()).norm(), 1e-9);  // starts where the robot is
  EXPECT_LT(start.yd_m_ref.norm(), 1e-9);
  const auto end = gen.step(standing(2.0 - 1e-9));
  // the trunk coordinates are held, the swing feet are 10 cm up
  EXPECT_LT((end.y_m_ref.head<4>() - y0.segment<4>(hl::kYm)).norm(), 1e-6);
  for (int j = 0; j < 2; ++j) {
    const hm::Leg leg = j == 0 ? hm::Leg::LF : hm::Leg::RH;
    const Eigen::Vector3d lifted =
        hm::leg_forward_kinematics(model(), leg, end.y_m_ref.segment<3>(hl::kMswing + 3 * j));
    const Eigen::Vector3d before =
        hm::leg_forward_kinematics(model(), leg, hm::joint_positions(in.q).segment<3>(3 * hm::leg_index(leg)));
    EXPECT_NEAR((lifted - before).z(), 0.1, 1e-6);
    EXPECT_NEAR((lifted - before).head<2>().norm(), 0.0, 1e-6);
  }
  // halfway the blend moves at its fastest and its rate is the derivative
  const double h = 1e-4;
  const hl::MotionVector a = gen.step(standing(1.5 - h)).y_m_ref;
  const hl::MotionVector mid_rate = gen.step(standing(1.5)).yd_m_ref;
  const hl::MotionVector b = gen.step(standing(1.5 + h)).y_m_ref;
  EXPECT_LT((mid_rate - (b - a) / (2 * h)).norm(), 1e-5);
  EXPECT_GT(mid_rate.norm(), 0.1);
}

TEST(MotionGenerator, BalanceReferenceIsPreviewedAheadOfTime) {
  mg::MotionParams params;
  params.preview_dt_s = 0.01;
  params.preview_samples = 100;
  mg::MotionGenerator gen(model(), lift_balance_down(), params);
  gen.step(standing(0.0));
  const double y_h0 = gen.step(standing(1.0)).preview.y_d[0];
  // balance starts at 2.0; its ramp from 0 to 0.1 rad runs over phase time 1..2 s
  const auto& out = gen.step(standing(2.5));
  EXPECT_NEAR(out.y_h_ref, y_h0, 1e-12);
  EXPECT_EQ(out.preview.count, 100);
  EXPECT_NEAR(out.preview.y_d[50], y_h0 + 0.0, 1e-12);   // phase time 1.0
  EXPECT_NEAR(out.preview.y_d[75], y_h0 + 0.025, 1e-9);  // 1.25: a quarter up the ramp
  EXPECT_NEAR(out.preview.y_d[99], y_h0 + 0.049, 1e-9);  // 1.49
  EXPECT_NEAR(gen.y_h_reference(gen.phases()[2], 3.0), 0.1, 1e-12);
}

TEST(MotionGenerator, TouchDownBringsTheSwingJointsBack) {
  mg::MotionGenerator gen(model(), lift_balance_down(), {});
  gen.step(standing(0.0));
  const auto in = standing(1.0);
  gen.step(in);
  const auto& down = gen.step(standing(7.0 - 1e-9));
  EXPECT_EQ(down.kind, mg::PhaseKind::TouchDown);
  EXPECT_LT((down.y_m_ref.segment<3>(hl::kMswing) - hm::joint_positions(in.q).segment<3>(0)).norm(), 1e-6);
  EXPECT_LT((down.y_m_ref.segment<3>(hl::kMswing + 3) - hm::joint_positions(in.q).segment<3>(9)).norm(), 1e-6);
}

TEST(MotionGenerator, InconsistentPhaseListsAreRefused) {
  auto p = lift_balance_down();
  p.erase(p.begin() + 1);  // balance without a lift-off
  EXPECT_THROW(mg::MotionGenerator(model(), p, {}), std::invalid_argument);
  auto q = lift_balance_down();
  q[2].pair = hl::StancePair::LF_RH;  // balance on the other pair than lifted
  EXPECT_THROW(mg::MotionGenerator(model(), q, {}), std::invalid_argument);
  auto r = lift_balance_down();
  r.erase(r.begin() + 3);  // full stance with the legs still up
  EXPECT_THROW(mg::MotionGenerator(model(), r, {}), std::invalid_argument);
  auto s = lift_balance_down();
  s[1].duration_s = 0.0;
  EXPECT_THROW(mg::MotionGenerator(model(), s, {}), std::invalid_argument);
  EXPECT_THROW(mg::MotionGenerator(model(), {}, {}), std::invalid_argument);
}

}  // namespace
