// G_j and g_j (eqs. 6-19) against finite differences of the IK-based mapping
// q(y) (eq. 21), and the structure of G_j (feet fixed, rank, G_j S_p = 0).
#include "test_util.hpp"

using btest::hyq_model;

namespace {

struct MapFixture {
  hm::ConfigVector q;
  hb::SupportLine line;
  hb::VirtualVector y;
  hb::KinematicMapping km;
};

MapFixture setup_at(const hm::ConfigVector& q, hb::StancePair pair) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  MapFixture s;
  s.q = q;
  s.line = btest::line_of(q, pair);
  s.y = hb::virtual_coordinates(s.line, pair, q);
  hm::forward_kinematics(m, d, q);
  hm::foot_jacobians_from_kinematics(m, d, false);
  EXPECT_EQ(hb::compute_mapping(d, s.line, pair, 0.0, s.km), hb::MappingStatus::Ok);
  return s;
}

hm::ConfigVector q_of_y(const MapFixture& s, hb::StancePair pair, const hb::VirtualVector& y) {
  hm::ConfigVector q;
  EXPECT_EQ(hb::configuration_from_virtual(hyq_model(), s.line, pair, y, s.q.tail<hm::kNumJoints>(), q),
            hm::IkStatus::Ok);
  return q;
}

/// G_j and g_j at configuration q for velocity yd (g_j from the model with v = G_j yd).
void mapping_with_bias(const hm::ConfigVector& q, const hb::SupportLine& line, hb::StancePair pair,
                       const hb::VirtualVector& yd, hb::KinematicMapping& km) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::forward_kinematics(m, d, q);
  hm::foot_jacobians_from_kinematics(m, d, false);
  ASSERT_EQ(hb::compute_mapping(d, line, pair, 0.0, km), hb::MappingStatus::Ok);
  hb::VirtualVector yd0 = yd;
  yd0[hb::kY0] = 0.0;
  hm::compute_all_terms(m, d, q, km.G * yd0);
  hb::compute_mapping_bias(d, yd0, km);
}

}  // namespace

TEST(KinematicMapping, ChartRoundTrip) {
  std::mt19937 rng(11);
  for (int n = 0; n < 20; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    const hm::ConfigVector q2 = q_of_y(s, pair, s.y);
    EXPECT_LT((q2 - s.q).norm(), 1e-10) << (q2 - s.q).transpose();
  }
}

TEST(KinematicMapping, ColumnsAreFiniteDifferencesOfIkMapping) {
  std::mt19937 rng(12);
  const double h = 1e-6;
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    Eigen::MatrixXd G_fd(hm::kNv, hb::kNumVirtual);
    for (int j = 0; j < hb::kNumVirtual; ++j) {
      const auto q_of_t = [&](double t) {
        hb::VirtualVector y = s.y;
        y[j] += t;
        return q_of_y(s, pair, y);
      };
      G_fd.col(j) = btest::fd_velocity(q_of_t, h);
    }
    EXPECT_LT(btest::rel_err(s.km.G, G_fd), 1e-7) << "G\n" << s.km.G << "\nfd\n" << G_fd;
  }
}

TEST(KinematicMapping, BiasIsSecondDerivativeOfIkMapping) {
  // g_j = d/dt (G_j(q(y(t)))) y_dot along y(t) = y + y_dot t: nested central differences of q(y).
  std::mt19937 rng(13);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    hb::VirtualVector yd = btest::random_virtual(rng, 1.0);
    yd[hb::kY0] = 0.0;
    hb::KinematicMapping km;
    mapping_with_bias(s.q, s.line, pair, yd, km);
    const double h_outer = 1e-4, h_inner = 1e-5;
    const auto v_at = [&](double t) {
      const auto q_of_u = [&](double u) { return q_of_y(s, pair, s.y + yd * (t + u)); };
      return btest::fd_velocity(q_of_u, h_inner);
    };
    const hm::TangentVector v0 = v_at(0.0);
    EXPECT_LT(btest::rel_err(km.G * yd, v0), 1e-7);
    const hm::TangentVector vdot_fd = (v_at(h_outer) - v_at(-h_outer)) / (2 * h_outer);
    EXPECT_LT(btest::rel_err(km.g, vdot_fd), 1e-5) << "g  " << km.g.transpose() << "\nfd " << vdot_fd.transpose();
  }
}

TEST(KinematicMapping, BiasIsDerivativeOfMappedVelocity) {
  // Along the flow of v = G_j(q) y_dot (constant y_dot), d/dt (G_j(q(t)) y_dot) = g_j.
  std::mt19937 rng(14);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    hb::VirtualVector yd = btest::random_virtual(rng, 1.0);
    yd[hb::kY0] = 0.0;
    hb::KinematicMapping km;
    mapping_with_bias(s.q, s.line, pair, yd, km);
    const double h = 1e-5;
    const auto v_at = [&](double t) {
      hb::KinematicMapping kt;
      mapping_with_bias(q_of_y(s, pair, s.y + yd * t), s.line, pair, yd, kt);
      return hm::TangentVector(kt.G * yd);
    };
    const hm::TangentVector vdot_fd = (v_at(h) - v_at(-h)) / (2 * h);
    EXPECT_LT(btest::rel_err(km.g, vdot_fd), 1e-6);
  }
}

TEST(KinematicMapping, StanceFeetFixedAndFullRank) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(15);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    hm::forward_kinematics(m, d, s.q);
    hm::foot_jacobians_from_kinematics(m, d, false);
    const hb::StanceLegs l = hb::stance_legs(pair);
    for (hm::Leg leg : {l.front, l.hind}) {
      const Eigen::Matrix<double, 3, hb::kNumVirtual> JG = d.J_foot_world[hm::leg_index(leg)] * s.km.G;
      EXPECT_LT(JG.rightCols<hb::kNumVirtual - 1>().norm(), 1e-12);  // columns 1..12 keep the feet
      EXPECT_LT((JG.col(hb::kY0) - s.line.n).norm(), 1e-12);         // y_0 moves them across the line
    }
    // G_j S_p = 0: the pivot column moves no joint.
    EXPECT_LT(s.km.G.col(hb::kYp).tail<hm::kNumJoints>().norm(), 1e-12);
    // Columns 1..12 span the 12-dim feet-fixed velocity space; with y_0, rank 13.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd12(s.km.G.rightCols<hb::kNumVirtual - 1>());
    EXPECT_GT(svd12.singularValues().minCoeff(), 1e-3);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd13(s.km.G);
    EXPECT_GT(svd13.singularValues().minCoeff(), 1e-3);
    // ... and any feet-fixed velocity is in their span.
    Eigen::MatrixXd Jc;
    Eigen::VectorXd Jcdv;
    btest::stance_jacobian(d, pair, Jc, Jcdv);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(Jc);
    EXPECT_EQ(lu.dimensionOfKernel(), 12);
    const Eigen::MatrixXd K = lu.kernel();
    const Eigen::MatrixXd G12 = s.km.G.rightCols<hb::kNumVirtual - 1>();
    const Eigen::MatrixXd proj = G12 * G12.completeOrthogonalDecomposition().solve(K);
    EXPECT_LT((proj - K).norm(), 1e-9 * K.norm());
  }
}

TEST(KinematicMapping, ColumnsMoveTheirVirtualCoordinate) {
  // Moving along column j changes the chart coordinate j at rate 1 and no other.
  std::mt19937 rng(16);
  const double h = 1e-6;
  for (int n = 0; n < 6; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    for (int j = 1; j < hb::kNumVirtual; ++j) {
      const hm::TangentVector v = s.km.G.col(j);
      const hb::VirtualVector dy = (hb::virtual_coordinates(s.line, pair, hm::integrate(s.q, v, h)) -
                                    hb::virtual_coordinates(s.line, pair, hm::integrate(s.q, v, -h))) /
                                   (2 * h);
      hb::VirtualVector e = hb::VirtualVector::Zero();
      e[j] = 1.0;
      EXPECT_LT((dy - e).norm(), 1e-7) << "column " << j << ": " << dy.transpose();
    }
  }
}

TEST(KinematicMapping, VelocityDecomposition) {
  std::mt19937 rng(17);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    const hb::VirtualVector yd = btest::random_virtual(rng, 1.0);
    const hm::TangentVector v = s.km.G * yd;
    EXPECT_LT((hb::virtual_velocity(s.km, v) - yd).norm(), 1e-10);
    EXPECT_LT((hb::decompose_velocity(s.km, v, yd[hb::kYp], yd[hb::kYh]) - yd).norm(), 1e-10);
  }
}

TEST(KinematicMapping, StatesRatesMatchDecomposition) {
  // For feet-fixed motion, eqs. (2), (5) give the pivot and hip components of v = G_j y_dot.
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(18);
  for (int n = 0; n < 10; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const MapFixture s = setup_at(btest::random_stance(rng, pair), pair);
    hb::VirtualVector yd = btest::random_virtual(rng, 1.0);
    yd[hb::kY0] = 0.0;
    const hm::TangentVector v = s.km.G * yd;
    hm::compute_foot_jacobians(m, d, s.q, v);
    const hb::StanceLegs l = hb::stance_legs(pair);
    const int k1 = hm::leg_index(l.front), k2 = hm::leg_index(l.hind);
    const hb::VirtualPendulumState st =
        hb::compute_virtual_states(d.foot_pos_base[k1], d.foot_pos_base[k2],
                                   d.J_foot_base[k1].rightCols<hm::kNumJoints>() * v.tail<hm::kNumJoints>(),
                                   d.J_foot_base[k2].rightCols<hm::kNumJoints>() * v.tail<hm::kNumJoints>(),
                                   d.oMi[0].R.transpose().col(2), v.segment<3>(3));
    EXPECT_NEAR(st.yd_p, yd[hb::kYp], 1e-10);
    EXPECT_NEAR(st.yd_h, yd[hb::kYh], 1e-10);
  }
}
