// Virtual pendulum states, eqs. (1)-(5), against configurations with a known
// lean and hip angle, and the rates against finite differences.
#include "test_util.hpp"

using btest::hyq_model;

namespace {

hb::VirtualPendulumState states_of(const hm::ConfigVector& q, const hm::TangentVector& v, hb::StancePair pair) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::compute_foot_jacobians(m, d, q, v);
  const hb::StanceLegs l = hb::stance_legs(pair);
  const int k1 = hm::leg_index(l.front), k2 = hm::leg_index(l.hind);
  const int c1 = hm::v_index_of_joint(3 * k1), c2 = hm::v_index_of_joint(3 * k2);
  const Eigen::Vector3d v1 = d.J_foot_base[k1].middleCols<3>(c1) * v.segment<3>(c1);
  const Eigen::Vector3d v2 = d.J_foot_base[k2].middleCols<3>(c2) * v.segment<3>(c2);
  const Eigen::Matrix3d R = d.oMi[0].R;
  return hb::compute_virtual_states(d.foot_pos_base[k1], d.foot_pos_base[k2], v1, v2, R.transpose().col(2),
                                    v.segment<3>(3));
}

/// The robot rotated rigidly by beta about the support line.
hm::ConfigVector rotate_about_line(const hm::ConfigVector& q, const hb::SupportLine& line, double beta) {
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(beta, line.a).toRotationMatrix();
  const Eigen::Matrix3d R = hm::base_quaternion(q).normalized().toRotationMatrix();
  const Eigen::Vector3d o = line.pivot + Q * (q.head<3>() - line.pivot);
  return hm::make_configuration(o, Eigen::Quaterniond(Q * R), q.tail<hm::kNumJoints>());
}

/// Trunk pose changed to (R, o) with the stance feet kept by leg IK.
hm::ConfigVector with_trunk_pose(const hm::ConfigVector& q, hb::StancePair pair, const Eigen::Matrix3d& R,
                                 const Eigen::Vector3d& o) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::forward_kinematics(m, d, q);
  hm::JointVector j = q.tail<hm::kNumJoints>();
  const hb::StanceLegs l = hb::stance_legs(pair);
  for (hm::Leg leg : {l.front, l.hind}) {
    const int k = hm::leg_index(leg);
    const hm::LegIkResult ik =
        hm::leg_inverse_kinematics(m, leg, R.transpose() * (d.foot_pos_world[k] - o), j.segment<3>(3 * k));
    EXPECT_TRUE(ik.ok()) << hm::describe(m, leg, ik);
    j.segment<3>(3 * k) = ik.q;
  }
  return hm::make_configuration(o, Eigen::Quaterniond(R), j);
}

}  // namespace

TEST(VirtualStates, HomeStanceIsUpright) {
  for (hb::StancePair pair : {hb::StancePair::RF_LH, hb::StancePair::LF_RH}) {
    const hm::ConfigVector q = btest::home_stance(pair);
    const hb::VirtualPendulumState s = states_of(q, hm::TangentVector::Zero(), pair);
    ASSERT_TRUE(s.valid);
    // Symmetric posture: the pivot is straight below the trunk origin, the trunk level.
    EXPECT_NEAR(s.y_h, 0.0, 1e-12);
    EXPECT_NEAR(s.y_p, 0.0, 1e-12);
    EXPECT_NEAR(s.pivot_vtorso.y(), 0.0, 1e-12);
    EXPECT_LT(s.pivot_vtorso.z(), -0.4);
    // Level line in the trunk frame: E is the rotation by phi_t about z (eq. 1).
    const Eigen::Matrix3d Ez = Eigen::AngleAxisd(s.phi_t, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose();
    EXPECT_LT((s.E - Ez).norm(), 1e-12);
    // Front foot ahead: a_base points forward; RF-LH line runs front-right to hind-left.
    EXPECT_GT(s.a_base.x(), 0.7);
    EXPECT_EQ(s.phi_t < 0.0, pair == hb::StancePair::RF_LH);
  }
}

TEST(VirtualStates, KnownLeanAboutTheLine) {
  // Rigid rotation about the line: y_p changes by beta, y_h does not.
  for (hb::StancePair pair : {hb::StancePair::RF_LH, hb::StancePair::LF_RH}) {
    const hm::ConfigVector q0 = btest::stance_configuration(pair, 0.0, 0.07);
    const hb::SupportLine line = btest::line_of(q0, pair);
    const hb::VirtualPendulumState s0 = states_of(q0, hm::TangentVector::Zero(), pair);
    for (double beta : {-0.2, -0.02, 0.05, 0.3}) {
      const hb::VirtualPendulumState s = states_of(rotate_about_line(q0, line, beta), hm::TangentVector::Zero(), pair);
      EXPECT_NEAR(s.y_p, s0.y_p + beta, 1e-12);
      EXPECT_NEAR(s.y_h, s0.y_h, 1e-12);
      EXPECT_NEAR(s.psi, s0.psi + beta, 1e-12);
    }
  }
}

TEST(VirtualStates, PositiveLeanMovesTheTopTowardsMinusN) {
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q0 = btest::home_stance(pair);
  const hb::SupportLine line = btest::line_of(q0, pair);
  const hm::ConfigVector q = rotate_about_line(q0, line, 0.1);
  EXPECT_LT(line.n.dot(q.head<3>() - line.pivot), 0.0);  // trunk origin on the -n side
  EXPECT_GT(line.n.y(), 0.7);                            // n points to the robot's left
  EXPECT_NEAR(states_of(q, hm::TangentVector::Zero(), pair).y_p, 0.1, 1e-12);
}

TEST(VirtualStates, KnownHipAngle) {
  // Trunk rotated about the axis || a through its origin, feet kept by IK: y_h changes by beta.
  for (hb::StancePair pair : {hb::StancePair::RF_LH, hb::StancePair::LF_RH}) {
    const hm::ConfigVector q0 = btest::home_stance(pair);
    const hb::SupportLine line = btest::line_of(q0, pair);
    const Eigen::Matrix3d R0 = hm::base_quaternion(q0).toRotationMatrix();
    for (double beta : {-0.15, 0.04, 0.2}) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(beta, line.a).toRotationMatrix() * R0;
      const hb::VirtualPendulumState s =
          states_of(with_trunk_pose(q0, pair, R, q0.head<3>()), hm::TangentVector::Zero(), pair);
      EXPECT_NEAR(s.y_h, beta, 1e-10);
      EXPECT_NEAR(s.y_p, 0.0, 1e-10);
    }
  }
}

TEST(VirtualStates, SidewaysShiftGivesEq4) {
  // Level trunk moved by delta along n: pivot at (p_y, p_z) = (-delta, -h) in
  // vtorso, y_h = atan(p_y / p_z) = atan(delta / h), y_p = -y_h.
  const hb::StancePair pair = hb::StancePair::LF_RH;
  const hm::ConfigVector q0 = btest::home_stance(pair);
  const hb::SupportLine line = btest::line_of(q0, pair);
  const double h = line.z.dot(q0.head<3>() - line.pivot);
  for (double delta : {-0.06, 0.03}) {
    const Eigen::Vector3d o = q0.head<3>() + delta * line.n;
    const hb::VirtualPendulumState s = states_of(
        with_trunk_pose(q0, pair, hm::base_quaternion(q0).toRotationMatrix(), o), hm::TangentVector::Zero(), pair);
    EXPECT_NEAR(s.pivot_vtorso.y(), -delta, 1e-10);
    EXPECT_NEAR(s.pivot_vtorso.z(), -h, 1e-10);
    EXPECT_NEAR(s.y_h, std::atan(delta / h), 1e-10);
    EXPECT_NEAR(s.y_p, -std::atan(delta / h), 1e-10);
  }
}

TEST(VirtualStates, ChartCoordinatesAgree) {
  std::mt19937 rng(3);
  for (int n = 0; n < 20; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const hm::ConfigVector q = btest::random_stance(rng, pair);
    const hb::VirtualPendulumState s = states_of(q, hm::TangentVector::Zero(), pair);
    const hb::VirtualVector y = hb::virtual_coordinates(btest::line_of(q, pair), pair, q);
    EXPECT_NEAR(s.y_p, y[hb::kYp], 1e-10);
    EXPECT_NEAR(s.y_h, y[hb::kYh], 1e-10);
  }
}

TEST(VirtualStates, RatesAreTimeDerivatives) {
  // Eqs. (2), (5) against central differences of eqs. (3), (4) along any motion
  // (feet not necessarily fixed).
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int n = 0; n < 20; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const hm::ConfigVector q = btest::random_stance(rng, pair);
    hm::TangentVector v;
    for (int i = 0; i < hm::kNv; ++i) v[i] = btest::uniform(rng, -1, 1);
    const hb::VirtualPendulumState s = states_of(q, v, pair);
    const hb::VirtualPendulumState sp = states_of(hm::integrate(q, v, h), v, pair);
    const hb::VirtualPendulumState sm = states_of(hm::integrate(q, v, -h), v, pair);
    EXPECT_NEAR(s.yd_h, (sp.y_h - sm.y_h) / (2 * h), 1e-7);
    EXPECT_NEAR(s.yd_p, (sp.y_p - sm.y_p) / (2 * h), 1e-7);
    EXPECT_NEAR(s.psi_dot, (sp.psi - sm.psi) / (2 * h), 1e-7);
  }
}

TEST(VirtualStates, PaperEq2WhenLineLevelAndStillInTrunk) {
  // Joints still (feet fixed in the trunk), line level in the trunk frame:
  // y_p_dot + y_h_dot = (E omega)_x exactly.
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q = btest::home_stance(pair);
  hm::TangentVector v = hm::TangentVector::Zero();
  v.head<6>() << 0.3, -0.2, 0.1, 0.7, -0.4, 0.5;
  const hb::VirtualPendulumState s = states_of(q, v, pair);
  EXPECT_NEAR(s.psi_dot, s.psi_dot_eq2, 1e-12);
  EXPECT_NEAR(s.yd_h, 0.0, 1e-12);
}
