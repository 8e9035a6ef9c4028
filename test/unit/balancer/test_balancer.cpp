// The top-level Balancer: outputs, refusals, parameters.
#include "test_util.hpp"

using btest::hyq_model;

namespace {

hb::BalancerInput hold_input(const hm::ConfigVector& q, hb::StancePair pair) {
  hb::BalancerInput in = btest::input_from(q, hm::TangentVector::Zero(), pair);
  in.y_m_ref = hb::virtual_coordinates(btest::line_of(q, pair), pair, q).tail<hb::kNumMotion>();
  return in;
}

// hold_input's posture with a roll rate of the trunk (0.2 rad/s) that makes
// angular momentum the gravity moment does not explain: a push to the
// external-moment observer. One 4 ms step after the previous one.
hb::BalancerInput pushed_input(const hm::ConfigVector& q, hb::StancePair pair) {
  hm::TangentVector v = hm::TangentVector::Zero();
  v[3] = 0.2;
  hb::BalancerInput in = btest::input_from(q, v, pair);
  in.y_m_ref = hold_input(q, pair).y_m_ref;
  in.dt_s = 0.004;
  return in;
}

hm::ConfigVector rotate_about_line(const hm::ConfigVector& q, const hb::SupportLine& line, double beta) {
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(beta, line.a).toRotationMatrix();
  const Eigen::Matrix3d R = hm::base_quaternion(q).normalized().toRotationMatrix();
  return hm::make_configuration(line.pivot + Q * (q.head<3>() - line.pivot), Eigen::Quaterniond(Q * R),
                                q.tail<hm::kNumJoints>());
}

}  // namespace

TEST(Balancer, StandingPostureOutputs) {
  const hm::Model& m = hyq_model();
  for (hb::StancePair pair : {hb::StancePair::RF_LH, hb::StancePair::LF_RH}) {
    hb::Balancer bal(m, hb::BalancerParams{});
    const hm::ConfigVector q = btest::stance_configuration(pair, 0.01, -0.02);
    hb::BalancerOutput out;
    ASSERT_EQ(bal.step(hold_input(q, pair), out), hb::BalancerVerdict::Ok);
    EXPECT_EQ(out.stance, pair);
    EXPECT_NEAR(out.y_p, 0.01, 1e-10);
    EXPECT_NEAR(out.y_h, -0.02, 1e-10);
    EXPECT_NEAR(out.L, 0.0, 1e-12);
    EXPECT_NEAR(out.L_ddot, 0.0, 1e-12);
    EXPECT_NEAR(out.L_dot, -m.total_mass() * 9.81 * out.com_distance, 1e-9);
    EXPECT_GT(out.T_c, 0.2);
    EXPECT_GT(out.G_v, 0.0);
    EXPECT_NEAR(out.T_c * out.T_c, out.T_c2, 1e-12);
    EXPECT_EQ(out.y_c, 0.0);
    // the poles at -pole_factor / T_c (the shipped tuning)
    EXPECT_DOUBLE_EQ(out.pole, hb::BalancerParams{}.pole_factor / out.T_c);
    // Holding the posture: q_vip = q, q_dot_vip = 0.
    EXPECT_LT((out.q_vip - q.tail<hm::kNumJoints>()).norm(), 1e-10);
    EXPECT_LT(out.qd_vip.norm(), 1e-12);
    EXPECT_TRUE(out.tau_ff.allFinite());
    EXPECT_LT(out.yd_m.norm(), 1e-12);
    // Four-term law as published.
    EXPECT_NEAR(out.L_dddot, hb::balance_law(out.gains, out.L, out.L_dot, out.L_ddot, out.y_h, out.y_c), 1e-9);
    // Impedance gains: stance / swing legs.
    const hb::StanceLegs l = hb::stance_legs(pair);
    const hb::BalancerParams p;
    EXPECT_EQ(out.kp.segment<3>(3 * hm::leg_index(l.front)), p.kp_stance);
    EXPECT_EQ(out.kd.segment<3>(3 * hm::leg_index(l.swing[0])), p.kd_swing);
  }
}

TEST(Balancer, LeanProducesRestoringCommand) {
  // Leaning positive (CoM towards -n, d < 0) makes L_dot > 0; the command's
  // immediate effect must be to reduce the lean rate's growth: L''' < 0.
  const hm::Model& m = hyq_model();
  hb::Balancer bal(m, hb::BalancerParams{});
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q0 = btest::home_stance(pair);
  hb::BalancerOutput out0, out;
  ASSERT_EQ(bal.step(hold_input(q0, pair), out0), hb::BalancerVerdict::Ok);
  const hm::ConfigVector q = rotate_about_line(q0, btest::line_of(q0, pair), 0.03);
  ASSERT_EQ(bal.step(hold_input(q, pair), out), hb::BalancerVerdict::Ok);
  EXPECT_LT(out.com_distance, out0.com_distance);
  EXPECT_GT(out.L_dot, out0.L_dot);
  EXPECT_LT(out.L_dddot, out0.L_dddot);
}

TEST(Balancer, FeedforwardStaysWithinTheEffortLimits) {
  // A large lean asks for more than the joints can give: tau_ff is clamped to
  // the URDF's effort limits (the joint impedance rejects a reference beyond
  // them whole) and the step says so; a standing posture is not clamped.
  const hm::Model& m = hyq_model();
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q0 =
      btest::stance_configuration(pair, btest::balanced_lean(pair, 0.0), 0.0);  // at rest, d = 0
  hb::Balancer bal(m, hb::BalancerParams{});
  hb::BalancerOutput out;
  ASSERT_EQ(bal.step(hold_input(q0, pair), out), hb::BalancerVerdict::Ok);
  EXPECT_FALSE(out.tau_ff_saturated);
  EXPECT_EQ(out.tau_ff, out.tau_inverse_dynamics);
  hb::Balancer bal2(m, hb::BalancerParams{});
  const hm::ConfigVector q = rotate_about_line(q0, btest::line_of(q0, pair), 0.25);
  hb::BalancerInput in = hold_input(q, pair);
  in.base_angular_velocity = btest::line_of(q0, pair).a * 3.0;  // falling fast
  ASSERT_EQ(bal2.step(in, out), hb::BalancerVerdict::Ok);
  EXPECT_TRUE(out.tau_ff_saturated);
  EXPECT_TRUE((out.tau_ff.array().abs() <= m.effort_limits().array()).all());
  EXPECT_GT(out.tau_inverse_dynamics.cwiseAbs().maxCoeff(), m.effort_limits().maxCoeff());
}

TEST(Balancer, PostureBeyondAJointLimitIsClampedNotRefused) {
  const hm::Model& m = hyq_model();
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q = btest::stance_configuration(pair, btest::balanced_lean(pair, 0.0), 0.0);
  const hb::SupportLine line = btest::line_of(q, pair);
  int found = 0;
  for (double yaw : {0.3, 0.5, 0.7, 0.9, -0.3, -0.5, -0.7, -0.9}) {
    hb::BalancerInput in = hold_input(q, pair);
    in.y_m_ref[hb::kMyaw] += yaw;  // trunk yaw: the stance legs' HAA swing far
    hb::VirtualVector y = hb::virtual_coordinates(line, pair, q);
    y.tail<hb::kNumMotion>() = in.y_m_ref;
    hm::ConfigVector q_ik;
    if (hb::configuration_from_virtual(m, line, pair, y, q.tail<hm::kNumJoints>(), q_ik) != hm::IkStatus::OutOfLimits)
      continue;
    ++found;
    hb::Balancer bal(m, hb::BalancerParams{});
    hb::BalancerOutput out;
    EXPECT_EQ(bal.step(in, out), hb::BalancerVerdict::Ok) << "yaw " << yaw;
    EXPECT_TRUE(out.q_vip_saturated);
    EXPECT_TRUE((out.q_vip.array() >= m.lower_limits().array()).all() &&
                (out.q_vip.array() <= m.upper_limits().array()).all());
  }
  EXPECT_GT(found, 0) << "no trunk yaw put a stance joint beyond its limits";
  hb::Balancer bal(m, hb::BalancerParams{});
  hb::BalancerOutput out;
  ASSERT_EQ(bal.step(hold_input(q, pair), out), hb::BalancerVerdict::Ok);
  EXPECT_FALSE(out.q_vip_saturated);
}

TEST(Balancer, VelocityReferenceAndIkPose) {
  const hm::Model& m = hyq_model();
  hb::Balancer bal(m, hb::BalancerParams{});
  const hb::StancePair pair = hb::StancePair::LF_RH;
  const hm::ConfigVector q = btest::stance_configuration(pair, 0.0, 0.03);
  hb::BalancerInput in = hold_input(q, pair);
  // Ask for the trunk 2 cm lower and 1 cm forward: q_vip is q(y) of eq. (21).
  in.y_m_ref[hb::kMl] -= 0.02;
  in.y_m_ref[hb::kMs] += 0.01;
  in.yd_m_ref[hb::kMs] = 0.05;
  hb::BalancerOutput out;
  ASSERT_EQ(bal.step(in, out), hb::BalancerVerdict::Ok);
  const hb::SupportLine line = btest::line_of(q, pair);
  hb::VirtualVector y = hb::virtual_coordinates(line, pair, q);
  y.tail<hb::kNumMotion>() = in.y_m_ref;
  hm::ConfigVector q_ref;
  ASSERT_EQ(hb::configuration_from_virtual(m, line, pair, y, q.tail<hm::kNumJoints>(), q_ref), hm::IkStatus::Ok);
  EXPECT_LT((out.q_vip - q_ref.tail<hm::kNumJoints>()).norm(), 1e-12);
  EXPECT_GT((out.q_vip - q.tail<hm::kNumJoints>()).norm(), 1e-3);
  hb::VirtualVector yd = hb::VirtualVector::Zero();
  yd[hb::kYm + hb::kMs] = 0.05;
  EXPECT_LT((out.qd_vip - (bal.workspace().mapping.G * yd).tail<hm::kNumJoints>()).norm(), 1e-12);
  // The motion PD drives y_m towards the reference.
  EXPECT_LT(out.ydd_m[hb::kMl], 0.0);
  EXPECT_GT(out.ydd_m[hb::kMs], 0.0);
}

TEST(Balancer, Refusals) {
  const hm::Model& m = hyq_model();
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q = btest::home_stance(pair);
  hb::BalancerOutput out;
  {
    hb::Balancer bal(m, hb::BalancerParams{});
    hb::BalancerInput in = hold_input(q, pair);
    in.qd[3] = std::nan("");
    EXPECT_EQ(bal.step(in, out), hb::BalancerVerdict::InvalidInput);
    EXPECT_LT((out.q_vip - q.tail<hm::kNumJoints>()).norm(), 1e-15);  // hold the posture
    EXPECT_EQ(out.qd_vip.norm(), 0.0);
    EXPECT_TRUE(out.tau_ff.allFinite());
    EXPECT_GT(out.tau_ff.norm(), 1.0);  // gravity compensation
    in = hold_input(q, pair);
    in.q[0] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(bal.step(in, out), hb::BalancerVerdict::InvalidInput);
    EXPECT_TRUE(out.q_vip.allFinite());
    EXPECT_EQ(out.kp.norm(), 0.0);
    in = hold_input(q, pair);
    in.y_h_reference.count = 0;
    EXPECT_EQ(bal.step(in, out), hb::BalancerVerdict::InvalidInput);
    in.y_h_reference.count = hb::kMaxPreviewSamples + 1;
    EXPECT_EQ(bal.step(in, out), hb::BalancerVerdict::InvalidInput);
    in = hold_input(q, pair);
    in.stance = static_cast<hb::StancePair>(7);
    EXPECT_EQ(bal.step(in, out), hb::BalancerVerdict::InvalidInput);
    in = hold_input(q, pair);
    in.y_m_ref[hb::kMl] = 2.0;  // trunk 2 m above the line: unreachable
    EXPECT_EQ(bal.step(in, out), hb::BalancerVerdict::IkFailed);
    EXPECT_LT((out.q_vip - q.tail<hm::kNumJoints>()).norm(), 1e-15);
  }
  {
    hb::BalancerParams p;
    p.min_abs_G_v = 1e3;
    hb::Balancer bal(m, p);
    EXPECT_EQ(bal.step(hold_input(q, pair), out), hb::BalancerVerdict::GvTooSmall);
    EXPECT_GT(out.T_c, 0.0);  // the state up to the refusal is published
  }
  {
    hb::BalancerParams p;
    p.min_foot_distance = 5.0;
    hb::Balancer bal(m, p);
    EXPECT_EQ(bal.step(hold_input(q, pair), out), hb::BalancerVerdict::FeetTooClose);
  }
  {
    // Hanging below the line (robot turned over about it): T_c^2 < 0.
    hb::Balancer bal(m, hb::BalancerParams{});
    const hm::ConfigVector q_hang = rotate_about_line(q, btest::line_of(q, pair), 3.0);
    EXPECT_EQ(bal.step(hold_input(q_hang, pair), out), hb::BalancerVerdict::TcNotPositive);
    EXPECT_LT(out.T_c2, 0.0);
  }
  {
    hb::BalancerParams p;
    p.min_leg_inverse_condition = 0.99;
    hb::Balancer bal(m, p);
    EXPECT_EQ(bal.step(hold_input(q, pair), out), hb::BalancerVerdict::SingularStanceLeg);
  }
}

TEST(Balancer, FeedforwardChoiceAndPoleFactor) {
  const hm::Model& m = hyq_model();
  const hb::StancePair pair = hb::StancePair::LF_RH;
  const hm::ConfigVector q = btest::stance_configuration(pair, 0.02, 0.0);
  hb::BalancerParams p;
  p.feedforward = hb::Feedforward::Paper;
  p.pole_factor = 3.0;
  hb::Balancer bal(m, p);
  hb::BalancerOutput out;
  ASSERT_EQ(bal.step(hold_input(q, pair), out), hb::BalancerVerdict::Ok);
  // (within the effort limits: the clamp of FeedforwardStaysWithinTheEffortLimits)
  EXPECT_EQ(out.tau_ff, out.tau_paper.cwiseMax(-m.effort_limits()).cwiseMin(m.effort_limits()));
  EXPECT_NEAR(out.pole, 3.0 / out.T_c, 1e-12);
  // Paper feedforward = K_B q''_bal + gravity compensation.
  hm::Data d(m);
  hm::GravityCompensation gc;
  hm::compute_gravity_compensation(m, d, q, hb::stance_set(pair), gc);
  const hb::StanceLegs l = hb::stance_legs(pair);
  const int js = 3 * hm::leg_index(l.front), jw = 3 * hm::leg_index(l.swing[1]);
  EXPECT_LT(
      (out.tau_paper.segment<3>(js) - (p.kb_stance.cwiseProduct(out.qdd_bal.segment<3>(js)) + gc.tau.segment<3>(js)))
          .norm(),
      1e-9);
  EXPECT_LT(
      (out.tau_paper.segment<3>(jw) - (p.kb_swing.cwiseProduct(out.qdd_bal.segment<3>(jw)) + gc.tau.segment<3>(jw)))
          .norm(),
      1e-9);
}

TEST(Balancer, InverseDynamicsIsGravityCompensationWhenBalancedAtRest) {
  // CoM over the line, at rest, y_h = y_c, y_m = y_m,ref: L_dddot = 0, y_ddot = 0,
  // and the inverse dynamics (minimum-norm foot forces) is the model's gravity
  // compensation over the two feet.
  const hm::Model& m = hyq_model();
  for (hb::StancePair pair : {hb::StancePair::RF_LH, hb::StancePair::LF_RH}) {
    const double y_h = 0.04;
    const hm::ConfigVector q = btest::stance_configuration(pair, btest::balanced_lean(pair, y_h), y_h);
    hb::Balancer bal(m, hb::BalancerParams{});
    hb::BalancerInput in = hold_input(q, pair);
    in.y_h_reference.y_d[0] = y_h;
    hb::BalancerOutput out;
    ASSERT_EQ(bal.step(in, out), hb::BalancerVerdict::Ok);
    EXPECT_NEAR(out.com_distance, 0.0, 1e-12);
    EXPECT_NEAR(out.L_dddot, 0.0, 1e-8);
    EXPECT_LT(std::abs(out.ydd_p) + std::abs(out.ydd_h), 1e-8);
    hm::Data d(m);
    hm::GravityCompensation gc;
    hm::compute_gravity_compensation(m, d, q, hb::stance_set(pair), gc);
    EXPECT_TRUE(gc.balanced);
    EXPECT_LT((out.tau_inverse_dynamics - gc.tau).norm(), 1e-7 * gc.tau.norm());
    EXPECT_LT(out.qdd_bal.norm(), 1e-8);
  }
}

// The momentum observer recovers a constant external moment about the line
// from L alone: integrate L_dot = -m g d + M with a known M and d.
TEST(ExternalMomentObserver, RecoversAConstantMoment) {
  hyq::balancer::ExternalMomentObserver obs;
  const double M = 9.0, dt = 0.004;
  double L = 0.0;
  for (int k = 0; k < 2500; ++k) {  // 10 s
    const double t = k * dt;
    const double gravity_moment = -5.0 * std::sin(0.7 * t);  // -m g d of some motion
    obs.update(L, gravity_moment, dt, 2.0, 50.0);
    L += dt * (gravity_moment + M);
  }
  EXPECT_NEAR(obs.M_hat, M, 0.05);
  obs.reset();
  EXPECT_EQ(obs.M_hat, 0.0);
  // a clamp bounds the estimate
  hyq::balancer::ExternalMomentObserver clamped;
  L = 0.0;
  for (int k = 0; k < 2500; ++k) {
    clamped.update(L, 0.0, dt, 2.0, 3.0);
    L += dt * M;
  }
  EXPECT_NEAR(clamped.M_hat, 3.0, 1e-12);
}

// With a foot other than the stance pair's on the ground, that foot's support
// is no push: the observer holds its estimate through it, and follows L
// again once the foot is off.
TEST(Balancer, TheMomentEstimateIsHeldWhileOtherFeetAreLoaded) {
  const hm::Model& m = hyq_model();
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q = btest::stance_configuration(pair, 0.0, 0.0);
  hb::BalancerParams params;
  params.observer_bandwidth = 2.0;
  hb::Balancer b(m, params);
  hb::BalancerOutput out;
  hb::BalancerInput in = hold_input(q, pair);
  in.dt_s = 0.004;
  ASSERT_EQ(b.step(in, out), hb::BalancerVerdict::Ok);
  // L that gravity does not explain: an estimate builds up
  const hb::BalancerInput pushed = pushed_input(q, pair);
  for (int k = 0; k < 5; ++k) ASSERT_EQ(b.step(pushed, out), hb::BalancerVerdict::Ok);
  const double M = out.external_moment;
  ASSERT_GT(std::abs(M), 1e-3);
  // the other feet down: held however L goes
  hb::BalancerInput loaded_moving = pushed, loaded_still = in;
  loaded_moving.other_feet_loaded = loaded_still.other_feet_loaded = true;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(b.step(k % 2 ? loaded_moving : loaded_still, out), hb::BalancerVerdict::Ok);
  EXPECT_DOUBLE_EQ(out.external_moment, M);
  // off again: the estimate moves (L_hat restarts from the measured L)
  for (int k = 0; k < 5; ++k) ASSERT_EQ(b.step(pushed, out), hb::BalancerVerdict::Ok);
  EXPECT_NE(out.external_moment, M);
}

// hip_share: the hip command carries the estimated moment, y_c + M/(m g G_v),
// the hip offset whose CoM shift (G_v per rad at constant L) makes L_dot = 0;
// keep_moment_across_pairs: the estimate survives a change of stance pair.
TEST(Balancer, TheHipCarriesTheEstimatedMomentAndKeepsItAcrossPairs) {
  const hm::Model& m = hyq_model();
  const hb::StancePair pair = hb::StancePair::RF_LH;
  const hm::ConfigVector q = btest::stance_configuration(pair, 0.0, 0.0);
  hb::BalancerParams lean;
  lean.observer_bandwidth = 2.0;
  hb::BalancerParams carry = lean;
  carry.hip_share = 1.0;
  carry.keep_moment_across_pairs = true;
  hb::Balancer b_lean(m, lean), b_carry(m, carry);
  hb::BalancerOutput o_lean, o_carry;
  hb::BalancerInput in = hold_input(q, pair);
  in.dt_s = 0.004;
  ASSERT_EQ(b_lean.step(in, o_lean), hb::BalancerVerdict::Ok);
  ASSERT_EQ(b_carry.step(in, o_carry), hb::BalancerVerdict::Ok);
  EXPECT_EQ(o_carry.external_moment, 0.0);
  // angular momentum that the gravity moment does not explain: a push
  const hb::BalancerInput pushed = pushed_input(q, pair);
  ASSERT_EQ(b_lean.step(pushed, o_lean), hb::BalancerVerdict::Ok);
  ASSERT_EQ(b_carry.step(pushed, o_carry), hb::BalancerVerdict::Ok);
  const double M = o_carry.external_moment;
  ASSERT_GT(std::abs(M), 1e-3);
  EXPECT_DOUBLE_EQ(o_lean.external_moment, M);
  EXPECT_NEAR(o_carry.G_v * (o_carry.y_c - o_lean.y_c), M / (m.total_mass() * 9.81), 1e-9 * std::abs(M) + 1e-12);
  // bounded by max_hip_offset
  hb::BalancerParams bounded = carry;
  bounded.max_hip_offset = 1e-6;
  hb::Balancer b_bounded(m, bounded);
  hb::BalancerOutput o_bounded;
  ASSERT_EQ(b_bounded.step(in, o_bounded), hb::BalancerVerdict::Ok);
  ASSERT_EQ(b_bounded.step(pushed, o_bounded), hb::BalancerVerdict::Ok);
  EXPECT_NEAR(std::abs(o_bounded.y_c - o_lean.y_c), 1e-6, 1e-12);
  // the next pair: restarted at 0 (lean), kept (carry)
  const hb::StancePair next = hb::StancePair::LF_RH;
  hb::BalancerInput in_next = hold_input(btest::stance_configuration(next, 0.0, 0.0), next);
  in_next.dt_s = 0.004;
  ASSERT_EQ(b_lean.step(in_next, o_lean), hb::BalancerVerdict::Ok);
  ASSERT_EQ(b_carry.step(in_next, o_carry), hb::BalancerVerdict::Ok);
  EXPECT_EQ(o_lean.external_moment, 0.0);
  EXPECT_DOUBLE_EQ(o_carry.external_moment, M);
  EXPECT_NE(o_carry.y_c, o_lean.y_c);
}
