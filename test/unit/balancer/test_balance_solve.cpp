// Combined solve (eq. 23) and the inverse-dynamics feedforward, checked
// through the full model's dynamics with the stance feet held.
#include "test_util.hpp"

using btest::hyq_model;

namespace {

struct Fixture {
  hm::ConfigVector q;
  hm::TangentVector v;
  hb::VirtualVector yd;
};

Fixture moving_stance(std::mt19937& rng, hb::StancePair pair) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  Fixture f;
  f.q = btest::random_stance(rng, pair);
  const hb::SupportLine line = btest::line_of(f.q, pair);
  hm::forward_kinematics(m, d, f.q);
  hm::foot_jacobians_from_kinematics(m, d, false);
  hb::KinematicMapping km;
  EXPECT_EQ(hb::compute_mapping(d, line, pair, 0.0, km), hb::MappingStatus::Ok);
  f.yd = btest::random_virtual(rng, 0.3);
  f.yd[hb::kY0] = 0.0;
  f.v = km.G * f.yd;
  return f;
}

}  // namespace

TEST(BalanceSolve, SatisfiesPivotRowAndRequestedJerk) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(31);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const Fixture f = moving_stance(rng, pair);
    const hb::SupportLine line = btest::line_of(f.q, pair);
    hb::KinematicMapping km;
    hm::forward_kinematics(m, d, f.q);
    hm::foot_jacobians_from_kinematics(m, d, false);
    ASSERT_EQ(hb::compute_mapping(d, line, pair, 0.0, km), hb::MappingStatus::Ok);
    hm::compute_all_terms(m, d, f.q, f.v);
    hb::compute_mapping_bias(d, f.yd, km);
    hb::VirtualDynamics vd;
    hb::compute_virtual_dynamics(d, km, m.gravity().norm(), vd);
    const double L3 = btest::uniform(rng, -500, 500);
    const hb::MotionVector ydd_m = btest::random_virtual(rng, 2.0).tail<hb::kNumMotion>();
    hb::BalanceSolution sol;
    ASSERT_TRUE(hb::solve_balance(vd.Hv, vd.Cv, L3, ydd_m, vd.gravity, sol));
    const double mg = vd.mass * vd.gravity;
    EXPECT_NEAR(vd.Hv.row(hb::kYp).dot(sol.ydd) + vd.Cv[hb::kYp], 0.0, 1e-9 * mg);            // passive pivot
    EXPECT_NEAR(-mg * (vd.J_d.dot(sol.ydd) + vd.Jd_dot_yd), L3, 1e-9 * (mg + std::abs(L3)));  // L''' = -m g d''
    EXPECT_NEAR(sol.w[hb::kY0], -L3 / vd.gravity, 1e-9 * mg);
    EXPECT_NEAR(sol.w[hb::kYp], 0.0, 1e-9 * mg);
    EXPECT_LT((sol.ydd.tail<hb::kNumMotion>() - ydd_m).norm(), 1e-15);
    EXPECT_NEAR(sol.det, -vd.mass * vd.Hv(hb::kYp, hb::kYp) * vd.G_v, 1e-9 * std::abs(sol.det));
  }
}

TEST(BalanceSolve, RefusesSingularSystem) {
  hb::VirtualMatrix Hv = hb::VirtualMatrix::Identity();
  Hv(hb::kY0, hb::kYp) = 1.0;
  Hv(hb::kY0, hb::kYh) = 2.0;
  Hv(hb::kYp, hb::kYp) = 0.5;
  Hv(hb::kYp, hb::kYh) = 1.0;  // rows 0 and p proportional: G_v = 0
  hb::BalanceSolution sol;
  EXPECT_FALSE(hb::solve_balance(Hv, hb::VirtualVector::Zero(), 1.0, hb::MotionVector::Zero(), 9.81, sol));
  EXPECT_FALSE(sol.ok);
}

TEST(BalanceSolve, InverseDynamicsTorquesRealiseTheSolution) {
  // Apply the balancer's tau_ff (inverse dynamics) to the full model with the
  // stance feet held: the accelerations are G y'' + g, the foot forces those of
  // the split, and the CoM jerk gives the commanded L'''.
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(32);
  hb::BalancerParams params;
  params.feedforward = hb::Feedforward::InverseDynamics;
  hb::Balancer bal(m, params);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const Fixture f = moving_stance(rng, pair);
    hb::BalancerInput in = btest::input_from(f.q, f.v, pair);
    const hb::VirtualVector y = hb::virtual_coordinates(btest::line_of(f.q, pair), pair, f.q);
    in.y_m_ref = y.tail<hb::kNumMotion>() + 0.02 * btest::random_virtual(rng).tail<hb::kNumMotion>();
    in.yd_m_ref = 0.1 * btest::random_virtual(rng).tail<hb::kNumMotion>();
    in.y_h_reference.y_d[0] = 0.05;
    hb::BalancerOutput out;
    ASSERT_EQ(bal.step(in, out), hb::BalancerVerdict::Ok) << hb::to_string(out.verdict);
    EXPECT_LT((bal.workspace().v - f.v).norm(), 1e-9);  // the feet-fixed input is kept
    EXPECT_LT(out.base_wrench_residual, 1e-8 * m.total_mass() * 9.81);
    // tau_ff is these torques within the effort limits (the random states can ask for more)
    EXPECT_EQ(out.tau_ff, out.tau_inverse_dynamics.cwiseMax(-m.effort_limits()).cwiseMin(m.effort_limits()));
    Eigen::Matrix<double, 6, 1> lambda;
    const hm::TangentVector vdot =
        btest::constrained_forward_dynamics(m, d, pair, f.q, f.v, out.tau_inverse_dynamics, nullptr, 0, 0, &lambda);
    EXPECT_LT(btest::rel_err(vdot, bal.workspace().vdot), 1e-8) << vdot.transpose() << "\n"
                                                                << bal.workspace().vdot.transpose();
    EXPECT_LT((lambda.head<3>() - out.foot_force[0]).norm(), 1e-7 * m.total_mass());
    EXPECT_LT((lambda.tail<3>() - out.foot_force[1]).norm(), 1e-7 * m.total_mass());
    // No squeeze along the line in the split.
    const hb::SupportLine line = btest::line_of(f.q, pair);
    EXPECT_NEAR(line.a.dot(out.foot_force[0] - out.foot_force[1]), 0.0, 1e-7 * m.total_mass());
    // G^T [0; tau] = w for the hip and motion rows.
    hm::TangentVector tau_full = hm::TangentVector::Zero();
    tau_full.tail<hm::kNumJoints>() = out.tau_inverse_dynamics;
    const hb::VirtualVector Gt_tau = bal.workspace().mapping.G.transpose() * tau_full;
    EXPECT_LT((Gt_tau.tail<hb::kNumVirtual - 2>() - bal.workspace().solution.w.tail<hb::kNumVirtual - 2>()).norm(),
              1e-8 * (1 + bal.workspace().solution.w.norm()));
    // CoM jerk -> L''' (with the CoM acceleration of the resulting motion).
    hm::compute_center_of_mass(m, d, f.q, f.v);
    const double dd = line.n.dot(d.J_com * vdot + d.com_Jdot_v);
    EXPECT_NEAR(-d.mass * m.gravity().norm() * dd, out.L_dddot, 1e-7 * (1 + std::abs(out.L_dddot)));
    // The swing legs follow y''_m, the stance legs keep the feet: q''_bal is the joint part of v_dot.
    EXPECT_LT((out.qdd_bal - vdot.tail<hm::kNumJoints>()).norm(), 1e-7 * (1 + vdot.norm()));
  }
}
