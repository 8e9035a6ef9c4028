// The balancer in closed loop with the full 18-DoF model, the two stance feet
// held by a stiff bilateral constraint (no simulator): from a lean, a push and
// a hip step, L -> 0 and the CoM comes over the support line.
#include "test_util.hpp"

using btest::hyq_model;

namespace {

struct LoopConfig {
  hb::StancePair pair = hb::StancePair::RF_LH;
  double lean = 0.02;    ///< initial y_p offset [rad]
  double push = 0.0;     ///< initial y_p rate [rad/s] (rigid rotation about the line)
  double y_h_ref = 0.0;  ///< hip reference after t_step (before: the initial y_h)
  double t_step = 0.0;
  bool preview = false;
  bool impedance_pd = false;  ///< add Kp (q_vip - q) + Kd (q_dot_vip - q_dot) at 1 kHz
  int balancer_every = 4;     ///< 250 Hz balancer, 1 kHz dynamics
  double duration = 3.0;
  hb::BalancerParams params;
};

struct LoopResult {
  bool ok = true;
  hb::BalancerVerdict verdict = hb::BalancerVerdict::Ok;
  double t_fail = -1.0;
  double max_abs_d = 0.0, max_abs_L = 0.0;
  double y_h_at_step = 0.0, min_y_h = 1e9, max_y_h = -1e9;
  double d_before_step = 0.0;  ///< CoM distance 0.2 s before the step
  double max_foot_drift = 0.0;
  double max_abs_tau = 0.0;  ///< largest joint torque commanded
  hb::BalancerOutput last;
};

LoopResult run_loop(const LoopConfig& c) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hb::Balancer bal(m, c.params);
  // Start balanced (CoM over the line), then lean by c.lean.
  hm::ConfigVector q = btest::stance_configuration(c.pair, btest::balanced_lean(c.pair, 0.0) + c.lean, 0.0);
  const hb::SupportLine line0 = btest::line_of(q, c.pair);
  const hb::VirtualVector y0 = hb::virtual_coordinates(line0, c.pair, q);
  hm::TangentVector v = hm::TangentVector::Zero();
  {  // a push: rigid rotation rate about the line
    hm::forward_kinematics(m, d, q);
    hm::foot_jacobians_from_kinematics(m, d, false);
    hb::KinematicMapping km;
    hb::compute_mapping(d, line0, c.pair, 0.0, km);
    v = km.G.col(hb::kYp) * c.push;
  }
  const Eigen::Vector3d feet0[2] = {line0.foot_front, line0.foot_hind};
  const double dt = 0.001;
  const int n = static_cast<int>(std::round(c.duration / dt));
  hb::BalancerInput in;
  hb::BalancerOutput out;
  LoopResult r;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    if (i % c.balancer_every == 0) {
      in = btest::input_from(q, v, c.pair);
      in.y_m_ref = y0.tail<hb::kNumMotion>();
      hb::PreviewWindow& w = in.y_h_reference;
      w.dt = 0.012;
      w.count = c.preview ? hb::kMaxPreviewSamples : 1;
      for (int k = 0; k < w.count; ++k) w.y_d[k] = (t + k * w.dt >= c.t_step) ? c.y_h_ref : y0[hb::kYh];
      const hb::BalancerVerdict verdict = bal.step(in, out);
      if (verdict != hb::BalancerVerdict::Ok) {
        r.ok = false;
        r.verdict = verdict;
        r.t_fail = t;
        break;
      }
      r.max_abs_d = std::max(r.max_abs_d, std::abs(out.com_distance));
      r.max_abs_L = std::max(r.max_abs_L, std::abs(out.L));
      r.min_y_h = std::min(r.min_y_h, out.y_h);
      r.max_y_h = std::max(r.max_y_h, out.y_h);
      if (c.t_step > 0 && std::abs(t - c.t_step) < 0.5 * dt * c.balancer_every) r.y_h_at_step = out.y_h;
      if (c.t_step > 0 && std::abs(t - (c.t_step - 0.2)) < 0.5 * dt * c.balancer_every)
        r.d_before_step = out.com_distance;
    }
    hm::JointVector tau = out.tau_ff;
    if (c.impedance_pd)
      tau += out.kp.cwiseProduct(out.q_vip - q.tail<hm::kNumJoints>()) +
             out.kd.cwiseProduct(out.qd_vip - v.tail<hm::kNumJoints>());
    r.max_abs_tau = std::max(r.max_abs_tau, tau.cwiseAbs().maxCoeff());
    // RK4 with tau held over the step; feet held by a stiff Baumgarte constraint.
    const auto acc = [&](const hm::ConfigVector& qs, const hm::TangentVector& vs) {
      return btest::constrained_forward_dynamics(m, d, c.pair, qs, vs, tau, feet0, 2500.0, 100.0);
    };
    const hm::TangentVector a1 = acc(q, v);
    const hm::TangentVector v2 = v + 0.5 * dt * a1;
    const hm::TangentVector a2 = acc(hm::integrate(q, v, 0.5 * dt), v2);
    const hm::TangentVector v3 = v + 0.5 * dt * a2;
    const hm::TangentVector a3 = acc(hm::integrate(q, v2, 0.5 * dt), v3);
    const hm::TangentVector v4 = v + dt * a3;
    const hm::TangentVector a4 = acc(hm::integrate(q, v3, dt), v4);
    q = hm::integrate(q, (v + 2 * v2 + 2 * v3 + v4) / 6.0, dt);
    v += dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    hm::forward_kinematics(m, d, q);
    for (int k = 0; k < 2; ++k) {
      const hb::StanceLegs l = hb::stance_legs(c.pair);
      const int leg = hm::leg_index(k == 0 ? l.front : l.hind);
      r.max_foot_drift = std::max(r.max_foot_drift, (d.foot_pos_world[leg] - feet0[k]).norm());
    }
    if (!q.allFinite()) {
      r.ok = false;
      break;
    }
  }
  r.last = out;
  return r;
}

void expect_balanced(const LoopResult& r, double y_h_ref) {
  ASSERT_TRUE(r.ok) << hb::to_string(r.verdict) << " at t = " << r.t_fail;
  EXPECT_LT(std::abs(r.last.L), 1e-3);
  EXPECT_LT(std::abs(r.last.L_dot), 0.05);  // = m g |d|: |d| < 0.06 mm
  EXPECT_LT(std::abs(r.last.com_distance), 1e-4);
  EXPECT_NEAR(r.last.y_h, y_h_ref, 1e-3);
  EXPECT_LT(r.max_foot_drift, 1e-4);
}

}  // namespace

TEST(ClosedLoop, RegulatesInitialLeanInverseDynamics) {
  for (hb::StancePair pair : {hb::StancePair::RF_LH, hb::StancePair::LF_RH}) {
    for (double factor : {2.0, 3.0}) {
      LoopConfig c;
      c.pair = pair;
      c.params.pole_factor = factor;
      c.duration = factor < 2.5 ? 4.0 : 3.0;
      const LoopResult r = run_loop(c);
      expect_balanced(r, 0.0);
      EXPECT_LT(r.max_abs_d, 0.02);
      std::printf(
          "[ info ] %s lean 0.02, p = %.0f/T_c: max |d| %.4f m, max |L| %.3f, max |tau| %.0f N m, final d %.2e m, L "
          "%.2e\n",
          hb::to_string(pair), factor, r.max_abs_d, r.max_abs_L, r.max_abs_tau, r.last.com_distance, r.last.L);
    }
  }
}

TEST(ClosedLoop, RegulatesLeanWithImpedancePd) {
  LoopConfig c;
  c.impedance_pd = true;
  c.params.pole_factor = 3.0;
  const LoopResult r = run_loop(c);
  expect_balanced(r, 0.0);
  std::printf("[ info ] with impedance PD: max |d| %.4f m, max |tau| %.0f N m, final d %.2e m, L %.2e\n", r.max_abs_d,
              r.max_abs_tau, r.last.com_distance, r.last.L);
}

TEST(ClosedLoop, RecoversFromAPush) {
  LoopConfig c;
  c.lean = 0.0;
  c.push = 0.15;  // rad/s about the line
  c.params.pole_factor =
      2.0;  // the configured poles: at 3/T_c the recovery needs more than the 150 N m the joints have
  c.duration = 4.0;
  const LoopResult r = run_loop(c);
  expect_balanced(r, 0.0);
  std::printf("[ info ] push 0.15 rad/s: max |d| %.4f m, max |L| %.2f, max |tau| %.0f N m\n", r.max_abs_d, r.max_abs_L,
              r.max_abs_tau);
}

TEST(ClosedLoop, HipStepWithPreviewLeansFirst) {
  // The step enters the 1.536 s preview window 0.5 s after the start.
  LoopConfig c;
  c.lean = 0.0;
  c.y_h_ref = 0.05;
  c.t_step = 0.5 + hb::kMaxPreviewSamples * 0.012;
  c.preview = true;
  c.duration = c.t_step + 3.0;
  c.params.pole_factor = 3.0;
  const LoopResult r = run_loop(c);
  expect_balanced(r, 0.05);
  EXPECT_GT(std::abs(r.d_before_step), 5e-4);  // the CoM leans before the step ...
  EXPECT_LT(std::abs(r.y_h_at_step), 0.002);   // ... while the hip waits for it
  EXPECT_GT(r.min_y_h, -0.001);                // no wrong-way hip motion
  EXPECT_LT(r.max_y_h, 0.05 * 1.2);            // overshoot (16 % in the linear plant at p T_c = 3)
  std::printf("[ info ] hip step 0.05 with preview: d 0.2 s before %.4f m, y_h at the step %.4f, min %.4f, max %.4f\n",
              r.d_before_step, r.y_h_at_step, r.min_y_h, r.max_y_h);
}

TEST(ClosedLoop, HipStepWithoutPreviewGoesTheWrongWayFirst) {
  LoopConfig c;
  c.lean = 0.0;
  c.y_h_ref = 0.05;
  c.t_step = 0.5;
  c.duration = 3.5;
  c.params.pole_factor = 3.0;
  const LoopResult r = run_loop(c);
  expect_balanced(r, 0.05);
  EXPECT_NEAR(r.d_before_step, 0.0, 1e-9);  // nothing happens before the step
  EXPECT_LT(r.min_y_h, -0.02);              // non-minimum phase: the hip first moves the other way
  std::printf("[ info ] hip step 0.05 without preview: min %.4f, max %.4f\n", r.min_y_h, r.max_y_h);
}
