// Virtual dynamics (docs/balance_controller.md §1, §5) from the full model: L, the row of the
// fictitious joint, L_dot = -m g d with the passive pivot, the plant identity
// y_h_dot = Y1 L + Y2 L_ddot, and T_c, G_v of the standing posture.
#include "test_util.hpp"

using btest::hyq_model;

namespace {

struct State {
  hm::ConfigVector q;
  hb::SupportLine line;
  hb::KinematicMapping km;
  hb::VirtualDynamics vd;
  hm::TangentVector v;
};

/// Virtual dynamics at q for the feet-fixed v = G_j yd (yd_0 ignored).
State state_at(const hm::ConfigVector& q, hb::StancePair pair, hb::VirtualVector yd, hm::Data& d) {
  const hm::Model& m = hyq_model();
  State s;
  s.q = q;
  s.line = btest::line_of(q, pair);
  hm::forward_kinematics(m, d, q);
  hm::foot_jacobians_from_kinematics(m, d, false);
  EXPECT_EQ(hb::compute_mapping(d, s.line, pair, 0.0, s.km), hb::MappingStatus::Ok);
  yd[hb::kY0] = 0.0;
  s.v = s.km.G * yd;
  hm::compute_all_terms(m, d, q, s.v);
  hb::compute_mapping_bias(d, yd, s.km);
  hb::compute_virtual_dynamics(d, s.km, m.gravity().norm(), s.vd);
  return s;
}

double line_momentum(const hm::ConfigVector& q, const hm::TangentVector& v, const hb::SupportLine& line) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::compute_momentum(m, d, q, v);
  return hm::angular_momentum_about_axis(d, line.pivot, line.a);
}

}  // namespace

TEST(VirtualDynamics, MomentumAboutTheLineIsThePivotRow) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(21);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const hb::VirtualVector yd = btest::random_virtual(rng);
    const State s = state_at(btest::random_stance(rng, pair), pair, yd, d);
    const double L_pivot_row = s.km.G.col(hb::kYp).dot(d.M * s.v);
    EXPECT_NEAR(s.vd.L, L_pivot_row, 1e-10 * (1 + std::abs(L_pivot_row)));
    hb::VirtualVector yd0 = yd;
    yd0[hb::kY0] = 0;
    EXPECT_NEAR(s.vd.L, s.vd.Hv.row(hb::kYp).dot(yd0), 1e-10 * (1 + std::abs(s.vd.L)));
  }
}

TEST(VirtualDynamics, FictitiousJointRowIsCoMAcrossTheLine) {
  // Row 0: H_0j = m J_d,j and C_0 = m J_d_dot y_dot, so row 0 reads m d_ddot = tau_0.
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(22);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const State s = state_at(btest::random_stance(rng, pair), pair, btest::random_virtual(rng), d);
    const double mass = s.vd.mass;
    EXPECT_LT((s.vd.Hv.row(hb::kY0) - mass * s.vd.J_d).norm(), 1e-9 * mass);
    EXPECT_NEAR(s.vd.Cv[hb::kY0], mass * s.vd.Jd_dot_yd, 1e-9 * mass);
  }
}

TEST(VirtualDynamics, LineMomentumRateIsGravityMomentWithPassivePivot) {
  // Any acceleration: dL/dt = G_p^T (H v_dot + C) - m g d. With the pivot row
  // (G_p^T (H v_dot + C) = 0): dL/dt = -m g d. Central differences of L along the motion.
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(23);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const State s = state_at(btest::random_stance(rng, pair), pair, btest::random_virtual(rng, 0.5), d);
    const double mg = s.vd.mass * s.vd.gravity;
    for (int variant = 0; variant < 2; ++variant) {
      hb::VirtualVector ydd = btest::random_virtual(rng, 2.0);
      ydd[hb::kY0] = 0.0;
      if (variant == 1) {  // solve the pivot row for yp''
        ydd[hb::kYp] = 0.0;
        ydd[hb::kYp] = -(s.vd.Cv[hb::kYp] + s.vd.Hv.row(hb::kYp).dot(ydd)) / s.vd.Hv(hb::kYp, hb::kYp);
      }
      const hm::TangentVector vdot = s.km.G * ydd + s.km.g;
      const double h = 1e-5;
      const auto L_at = [&](double t) {
        return line_momentum(hm::integrate(s.q, s.v + 0.5 * t * vdot, t), s.v + t * vdot, s.line);
      };
      const double Ldot_fd = (L_at(h) - L_at(-h)) / (2 * h);
      const double pivot_row = s.vd.Hv.row(hb::kYp).dot(ydd) + s.vd.Cv[hb::kYp];
      EXPECT_NEAR(Ldot_fd, pivot_row - mg * s.vd.d, 1e-5 * mg);
      if (variant == 1) {
        EXPECT_NEAR(Ldot_fd, s.vd.L_dot, 1e-5 * mg);
      }
    }
  }
}

TEST(VirtualDynamics, PlantIdentityWithMotionLocked) {
  // y_m locked: y_h_dot = Y1 L + Y2 L_ddot (docs/balance_controller.md §1).
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(24);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    hb::VirtualVector yd = hb::VirtualVector::Zero();
    yd[hb::kYp] = btest::uniform(rng, -1, 1);
    yd[hb::kYh] = btest::uniform(rng, -1, 1);
    const State s = state_at(btest::random_stance(rng, pair), pair, yd, d);
    ASSERT_GT(s.vd.T_c2, 0.0);
    EXPECT_NEAR(yd[hb::kYh], s.vd.Y1 * s.vd.L + s.vd.Y2 * s.vd.L_ddot, 1e-9);
    EXPECT_NEAR(s.vd.Y2 / s.vd.Y1, -s.vd.T_c2, 1e-12);
  }
}

TEST(VirtualDynamics, StandingPostureNumbers) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  for (hb::StancePair pair : {hb::StancePair::RF_LH, hb::StancePair::LF_RH}) {
    const State s = state_at(btest::home_stance(pair), pair, hb::VirtualVector::Zero(), d);
    const double h_com = s.line.z.dot(d.com - s.line.pivot);
    // T_c^2 = h/g for a point mass; the distributed inertia makes it a little longer.
    EXPECT_GT(s.vd.T_c2, h_com / s.vd.gravity);
    EXPECT_LT(s.vd.T_c2, 1.6 * h_com / s.vd.gravity);
    EXPECT_NEAR(s.vd.J_d[hb::kYp], -h_com, 1e-12);  // J_dp = -(CoM height over the line)
    EXPECT_GT(s.vd.G_v, 1e-3);
    EXPECT_NEAR(s.vd.L, 0.0, 1e-12);
    std::printf(
        "[ info ] %s: m %.2f kg, CoM height %.3f m, d %.4f m, T_c %.4f s, G_v %.4f m/rad, H_pp %.2f, H_ph %.3f, J_dh "
        "%.4f\n",
        hb::to_string(pair), s.vd.mass, h_com, s.vd.d, s.vd.T_c, s.vd.G_v, s.vd.Hv(1, 1), s.vd.Hv(1, 2),
        s.vd.J_d[hb::kYh]);
  }
}
