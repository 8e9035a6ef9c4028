// PostureScript: joint targets put the feet where the script says, rates are
// the derivative of the targets, stance switches at the right keyframes, and
// an unreachable script is refused at construction.
#include <gtest/gtest.h>

#include "hyq/model/hyq_model.hpp"
#include "hyq/scenario/posture_script.hpp"

namespace {

namespace hm = hyq::model;
using hyq::scenario::PostureKeyframe;
using hyq::scenario::PostureScript;
using hyq::scenario::PostureSway;
using hyq::scenario::Vector6d;

const hm::Model& model() {
  static const hm::Model m = hm::Model::from_urdf_file(HYQ_TEST_URDF);
  return m;
}

hm::JointVector nominal() {
  hm::JointVector q;
  q << -0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5;
  return q;
}

std::vector<PostureKeyframe> lift_script() {
  std::vector<PostureKeyframe> k(4);
  k[0].t_s = 0.0;
  k[1].t_s = 2.0;
  k[1].trunk << -0.10, -0.09, 0.02, 0.0, 0.05, 0.1;
  k[2].t_s = 3.0;
  k[2].trunk = k[1].trunk;
  k[2].foot_offset[0] = Eigen::Vector3d(0.02, 0.0, 0.08);
  k[2].stance = {false, true, true, true};
  k[3].t_s = 4.0;
  k[3].trunk = k[1].trunk;
  return k;
}

// Feet in the stance frame for joints q and a trunk pose x.
std::array<Eigen::Vector3d, 4> feet_in_stance_frame(const hm::JointVector& q, const Vector6d& x) {
  hm::Data d(model());
  const Eigen::Quaterniond R(hm::rpy_to_rotation(x.tail<3>()));
  hm::forward_kinematics(model(), d, hm::make_configuration(x.head<3>(), R, q));
  hm::update_frame_placements(model(), d);
  return d.foot_pos_world;
}

TEST(PostureScript, HoldsTheNominalPostureAtTheStartAndBeforeIt) {
  PostureScript s(model(), nominal(), lift_script());
  EXPECT_LT((s.evaluate(0.0).q_des - nominal()).norm(), 1e-9);
  EXPECT_LT((s.evaluate(-3.0).q_des - nominal()).norm(), 1e-9);
  EXPECT_LT(s.evaluate(-3.0).qd_des.norm(), 1e-9);
}

TEST(PostureScript, FeetGoWhereTheScriptSays) {
  PostureScript s(model(), nominal(), lift_script());
  for (double t : {0.7, 2.0, 2.5, 3.0, 3.6}) {
    const auto& out = s.evaluate(t);
    ASSERT_TRUE(out.ok) << t;
    const auto feet = feet_in_stance_frame(out.q_des, s.trunk_at(t));
    for (int f = 0; f < 4; ++f)
      EXPECT_LT((feet[f] - (s.nominal_feet()[f] + s.foot_offset_at(f, t))).norm(), 1e-9) << "t " << t << " foot " << f;
  }
  // the lifted foot is 8 cm up at the keyframe, the others did not move
  EXPECT_NEAR(s.foot_offset_at(0, 3.0).z(), 0.08, 1e-12);
  EXPECT_NEAR(s.foot_offset_at(1, 3.0).norm(), 0.0, 1e-12);
}

TEST(PostureScript, RatesAreTheDerivativeOfTheTargets) {
  std::vector<PostureSway> sway(1);
  sway[0].start_s = 0.0;
  sway[0].end_s = 4.0;
  sway[0].amplitude << 0.03, 0.02, 0.01, 0.04, 0.03, 0.02;
  sway[0].frequency_hz = 0.7;
  PostureScript s(model(), nominal(), lift_script(), sway);
  for (double t : {0.5, 1.3, 2.4, 3.3}) {
    const double h = 1e-3;
    const hm::JointVector qp = s.evaluate(t + h).q_des, qm = s.evaluate(t - h).q_des;
    const hm::JointVector qd = s.evaluate(t).qd_des;
    EXPECT_LT((qd - (qp - qm) / (2 * h)).norm(), 1e-4 * (1 + qd.norm())) << t;
    EXPECT_GT(qd.norm(), 1e-3) << t;  // the script does move
  }
}

TEST(PostureScript, AFootStopsCarryingWeightWhenItsLiftStartsAndAgainOnceDown) {
  PostureScript s(model(), nominal(), lift_script());
  EXPECT_TRUE(s.evaluate(1.9).stance[0]);
  const auto& lifting = s.evaluate(2.01);
  EXPECT_FALSE(lifting.stance[0]);
  EXPECT_TRUE(lifting.stance[1] && lifting.stance[2] && lifting.stance[3]);
  EXPECT_FALSE(s.evaluate(3.9).stance[0]);
  EXPECT_TRUE(s.evaluate(4.0).stance[0]);
  EXPECT_TRUE(s.evaluate(9.0).stance[0]);
}

TEST(PostureScript, FeedforwardCarriesTheWeightOnTheStanceFeet) {
  PostureScript s(model(), nominal(), lift_script());
  // with LF in the air, its torques only hold the leg itself up: far smaller
  // than a stance leg's
  const auto& out = s.evaluate(2.5);
  EXPECT_LT(out.tau_ff.segment<3>(0).norm(), 0.3 * out.tau_ff.segment<3>(9).norm());
  const auto& four = s.evaluate(0.0);
  EXPECT_GT(four.tau_ff.segment<3>(0).norm(), 10.0);
}

TEST(PostureScript, UnreachableScriptIsRefusedAtConstruction) {
  auto k = lift_script();
  k[1].trunk[2] = 0.5;  // trunk 50 cm up: the legs cannot reach the ground
  EXPECT_THROW(PostureScript(model(), nominal(), k), std::invalid_argument);
  auto unordered = lift_script();
  unordered[2].t_s = 1.0;
  EXPECT_THROW(PostureScript(model(), nominal(), unordered), std::invalid_argument);
}

}  // namespace
