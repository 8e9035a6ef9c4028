// Dynamics against independent truths: kinetic energy of finite-difference
// link velocities, energy/power (H-dot - 2C skew), potential-energy gradient,
// momentum balance and conservation in free flight.
#include "test_util.hpp"

using testutil::fd_along;
using testutil::hyq_model;
using testutil::rel_err;

namespace {

using Matrix6N = Eigen::Matrix<double, 6, hm::kNv>;

/// Kinetic energy from finite-difference link velocities (no spatial algebra).
double fd_kinetic_energy(const hm::Model& m, const hm::ConfigVector& q, const hm::TangentVector& v) {
  std::vector<Eigen::Vector3d> cdot, omega;
  testutil::fd_body_velocities(m, q, v, cdot, omega);
  const testutil::BodyPoses p = testutil::body_poses(m, q);
  double T = 0.0;
  for (int i = 0; i < m.num_bodies(); ++i)
    T += m.body(i).inertia.m * cdot[i].squaredNorm() +
         omega[i].dot(testutil::world_inertia_about_com(m, i, p.R[i]) * omega[i]);
  return 0.5 * T;
}

/// World spatial Jacobians ([lin; ang] at the world origin) of every body,
/// built here from the joint axes and origins of the forward kinematics.
std::vector<Matrix6N> spatial_jacobians(const hm::Model& m, const hm::ConfigVector& q) {
  hm::Data d(m);
  hm::forward_kinematics(m, d, q);
  std::vector<Matrix6N> J(m.num_bodies(), Matrix6N::Zero());
  const Eigen::Matrix3d R0 = d.oMi[0].R;
  const Eigen::Vector3d p0 = d.oMi[0].p;
  for (int b = 0; b < m.num_bodies(); ++b) {
    for (int c = 0; c < 3; ++c) {
      J[b].block<3, 1>(0, c) = R0.col(c);
      J[b].block<3, 1>(0, 3 + c) = p0.cross(R0.col(c));
      J[b].block<3, 1>(3, 3 + c) = R0.col(c);
    }
    for (int k = b; k > 0; k = m.body(k).parent) {
      const Eigen::Vector3d w = d.oMi[k].R * m.body(k).axis;
      const int col = hm::v_index_of_joint(m.body(k).joint);
      J[b].block<3, 1>(0, col) = d.oMi[k].p.cross(w);
      J[b].block<3, 1>(3, col) = w;
    }
  }
  return J;
}

/// World spatial inertias [[m I, -m[c]], [m[c], Ic - m[c]^2]].
std::vector<hm::Matrix6d> spatial_inertias(const hm::Model& m, const hm::ConfigVector& q) {
  const testutil::BodyPoses p = testutil::body_poses(m, q);
  std::vector<hm::Matrix6d> I(m.num_bodies());
  for (int b = 0; b < m.num_bodies(); ++b) {
    const double mb = m.body(b).inertia.m;
    const Eigen::Matrix3d S = hm::skew(p.com[b]);
    I[b] << mb * Eigen::Matrix3d::Identity(), -mb * S, mb * S,
        testutil::world_inertia_about_com(m, b, p.R[b]) - mb * S * S;
  }
  return I;
}

hm::Matrix6d crm(const hm::Vector6d& V) {  // V x   ([lin; ang])
  hm::Matrix6d X = hm::Matrix6d::Zero();
  X.topLeftCorner<3, 3>() = hm::skew(V.tail<3>());
  X.topRightCorner<3, 3>() = hm::skew(V.head<3>());
  X.bottomRightCorner<3, 3>() = hm::skew(V.tail<3>());
  return X;
}
hm::Matrix6d crf(const hm::Vector6d& V) { return -crm(V).transpose(); }  // V x*
hm::Matrix6d crf_bar(const hm::Vector6d& h) {                            // X m = m x* h
  hm::Matrix6d X = hm::Matrix6d::Zero();
  X.topRightCorner<3, 3>() = -hm::skew(h.head<3>());
  X.bottomLeftCorner<3, 3>() = -hm::skew(h.head<3>());
  X.bottomRightCorner<3, 3>() = -hm::skew(h.tail<3>());
  return X;
}

/// Coriolis matrix C = sum_b J_b^T (I_b Jdot_b + B(I_b, V_b) J_b),
/// B = 1/2 ((V x*) I - I (V x) + (I V) xbar*)  (Echeandia & Wensing 2021),
/// with Jdot_b by finite differences along the motion.
hm::MatrixNv coriolis_matrix(const hm::Model& m, const hm::ConfigVector& q, const hm::TangentVector& v) {
  const double h = 1e-5;
  const auto J = spatial_jacobians(m, q);
  const auto Jp = spatial_jacobians(m, hm::integrate(q, v, h));
  const auto Jm = spatial_jacobians(m, hm::integrate(q, v, -h));
  const auto I = spatial_inertias(m, q);
  hm::MatrixNv C = hm::MatrixNv::Zero();
  for (int b = 0; b < m.num_bodies(); ++b) {
    const Matrix6N Jdot = (Jp[b] - Jm[b]) / (2 * h);
    const hm::Vector6d V = J[b] * v;
    const hm::Matrix6d B = 0.5 * (crf(V) * I[b] - I[b] * crm(V) + crf_bar(I[b] * V));
    C += J[b].transpose() * (I[b] * Jdot + B * J[b]);
  }
  return C;
}

struct State {
  hm::ConfigVector q;
  hm::TangentVector v;
};

/// Classic RK4 on (q in R^19, v) with zero torques (free flight).
State rk4(const hm::Model& m, hm::Data& d, const State& s, double dt) {
  auto f = [&](const State& x, hm::ConfigVector& dq, hm::TangentVector& dv) {
    dq = hm::configuration_derivative(x.q, x.v);
    dv = hm::forward_dynamics(m, d, x.q, x.v, hm::TangentVector::Zero());
  };
  hm::ConfigVector k1q, k2q, k3q, k4q;
  hm::TangentVector k1v, k2v, k3v, k4v;
  f(s, k1q, k1v);
  f({s.q + 0.5 * dt * k1q, s.v + 0.5 * dt * k1v}, k2q, k2v);
  f({s.q + 0.5 * dt * k2q, s.v + 0.5 * dt * k2v}, k3q, k3v);
  f({s.q + dt * k3q, s.v + dt * k3v}, k4q, k4v);
  return {s.q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q), s.v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)};
}

double total_energy(const hm::Model& m, hm::Data& d, const State& s) {
  return hm::kinetic_energy(m, d, s.q, s.v) + hm::potential_energy(m, d, s.q);
}

hm::Force momentum(const hm::Model& m, hm::Data& d, const State& s) {
  hm::compute_momentum(m, d, s.q, s.v);
  return d.h_world;
}

}  // namespace

TEST(Dynamics, MassMatrixSymmetricPositiveDefinite) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(10);
  for (int n = 0; n < 50; ++n) {
    const hm::MatrixNv& H = hm::crba(m, d, testutil::random_config(rng));
    EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
    Eigen::SelfAdjointEigenSolver<hm::MatrixNv> es(H);
    EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6);
    EXPECT_NEAR(H(0, 0), m.total_mass(), 1e-12);
  }
}

TEST(Dynamics, MassMatrixEqualsKineticEnergyOfFiniteDifferenceLinkVelocities) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(11);
  for (int n = 0; n < 4; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    const hm::MatrixNv H = hm::crba(m, d, q);
    hm::MatrixNv Hfd;
    std::vector<double> Ti(hm::kNv);
    for (int i = 0; i < hm::kNv; ++i) {
      Ti[i] = fd_kinetic_energy(m, q, testutil::unit(i));
      Hfd(i, i) = 2.0 * Ti[i];
    }
    for (int i = 0; i < hm::kNv; ++i)
      for (int j = i + 1; j < hm::kNv; ++j)
        Hfd(i, j) = Hfd(j, i) = fd_kinetic_energy(m, q, testutil::unit(i) + testutil::unit(j)) - Ti[i] - Ti[j];
    EXPECT_LT(rel_err(H, Hfd), 1e-6);
    // 1/2 v^T H v = kinetic energy for a random v.
    const hm::TangentVector v = testutil::random_velocity(rng);
    EXPECT_NEAR(0.5 * v.dot(H * v), fd_kinetic_energy(m, q, v), 1e-6 * fd_kinetic_energy(m, q, v));
    EXPECT_NEAR(hm::kinetic_energy(m, d, q, v), 0.5 * v.dot(H * v), 1e-10 * v.dot(H * v));
    // And the sum of J^T I J with the test's own Jacobians.
    const auto J = spatial_jacobians(m, q);
    const auto I = spatial_inertias(m, q);
    hm::MatrixNv Hj = hm::MatrixNv::Zero();
    for (int b = 0; b < m.num_bodies(); ++b) Hj += J[b].transpose() * I[b] * J[b];
    EXPECT_LT(rel_err(H, Hj), 1e-12);
  }
}

TEST(Dynamics, HdotMinus2CIsSkewSymmetricAndCvMatchesRnea) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(12);
  for (int n = 0; n < 10; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    const hm::TangentVector v = testutil::random_velocity(rng, 2.0);
    const hm::MatrixNv C = coriolis_matrix(m, q, v);
    const Eigen::MatrixXd Hdot = fd_along(
        [&](const hm::ConfigVector& x) {
          hm::Data dd(m);
          return Eigen::MatrixXd(hm::crba(m, dd, x));
        },
        q, v, 1e-5);
    const Eigen::MatrixXd S = Hdot - 2.0 * C;
    EXPECT_LT((S + S.transpose()).norm(), 1e-6 * Hdot.norm());
    const hm::TangentVector nle = hm::non_linear_effects(m, d, q, v);
    const hm::TangentVector g = hm::compute_generalized_gravity(m, d, q);
    EXPECT_LT(rel_err(nle - g, C * v), 1e-6);
  }
}

TEST(Dynamics, GravityIsTheGradientOfPotentialEnergy) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(13);
  for (int n = 0; n < 20; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    const Eigen::MatrixXd grad = testutil::fd_jacobian(
        [&](const hm::ConfigVector& x) {
          hm::Data dd(m);
          return Eigen::VectorXd::Constant(1, hm::potential_energy(m, dd, x));
        },
        q);
    const hm::TangentVector g = hm::compute_generalized_gravity(m, d, q);
    EXPECT_LT(rel_err(g, grad.transpose()), 1e-6);
    EXPECT_LT(rel_err(hm::rnea(m, d, q, hm::TangentVector::Zero(), hm::TangentVector::Zero()), g), 1e-12);
    EXPECT_LT(rel_err(hm::non_linear_effects(m, d, q, hm::TangentVector::Zero()), g), 1e-12);
    EXPECT_LT(rel_err(hm::joint_gravity_torques(m, d, q), g.tail<hm::kNumJoints>()), 1e-15);
  }
}

TEST(Dynamics, RneaCrbaAndForwardDynamicsAreConsistent) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(14);
  for (int n = 0; n < 20; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    const hm::TangentVector v = testutil::random_velocity(rng, 2.0);
    const hm::TangentVector a = testutil::random_velocity(rng, 5.0);
    const hm::MatrixNv H = hm::crba(m, d, q);
    const hm::TangentVector nle = hm::non_linear_effects(m, d, q, v);
    const hm::TangentVector tau = hm::rnea(m, d, q, v, a);
    EXPECT_LT(rel_err(tau, H * a + nle), 1e-12);
    const hm::TangentVector qdd = hm::forward_dynamics(m, d, q, v, tau);
    EXPECT_LT(rel_err(qdd, a), 1e-9);
    // compute_all_terms gives the same terms.
    hm::Data all(m);
    hm::compute_all_terms(m, all, q, v);
    EXPECT_LT(rel_err(all.M, H), 1e-15);
    EXPECT_LT(rel_err(all.nle, nle), 1e-15);
    EXPECT_LT(rel_err(all.g, hm::compute_generalized_gravity(m, d, q)), 1e-15);
  }
}

TEST(Dynamics, MomentumRateEqualsGravityInFreeFlight) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(15);
  for (int n = 0; n < 10; ++n) {
    const State s{testutil::random_config(rng), testutil::random_velocity(rng, 2.0)};
    const double dt = 1e-4;
    const hm::Force hp = momentum(m, d, rk4(m, d, s, dt));
    const hm::Force hm_ = momentum(m, d, rk4(m, d, s, -dt));
    const hm::Vector6d hdot = (hp.vector() - hm_.vector()) / (2 * dt);
    hm::compute_center_of_mass(m, d, s.q);
    const Eigen::Vector3d W = m.total_mass() * m.gravity();
    hm::Vector6d ext;
    ext << W, d.com.cross(W);  // gravity wrench about the world origin
    EXPECT_LT(rel_err(hdot, ext), 1e-6) << hdot.transpose() << " vs " << ext.transpose();
  }
}

TEST(Dynamics, FreeFlightConservesEnergyAndMomentum) {
  std::mt19937 rng(16);
  for (bool gravity : {true, false}) {
    const hm::Model m = gravity ? hyq_model() : hyq_model().with_gravity(Eigen::Vector3d::Zero());
    hm::Data d(m);
    State s{testutil::random_config(rng), testutil::random_velocity(rng, 1.0)};
    const double E0 = total_energy(m, d, s);
    const double T0 = hm::kinetic_energy(m, d, s.q, s.v);
    const hm::Force h0 = momentum(m, d, s);
    hm::compute_center_of_mass(m, d, s.q, s.v);
    hm::momentum_from_kinematics(m, d);
    const Eigen::Vector3d L0 = hm::centroidal_momentum(d).angular;
    const double dt = 1e-3;
    const int steps = 1000;  // 1 s
    for (int i = 0; i < steps; ++i) s = rk4(m, d, s, dt);
    const double t = steps * dt;
    const double E1 = total_energy(m, d, s);
    const hm::Force h1 = momentum(m, d, s);
    hm::compute_center_of_mass(m, d, s.q, s.v);
    hm::momentum_from_kinematics(m, d);
    const Eigen::Vector3d L1 = hm::centroidal_momentum(d).angular;
    EXPECT_NEAR(E1, E0, 1e-6 * T0) << "gravity " << gravity;
    // Linear momentum grows by m g t; centroidal angular momentum is constant.
    const Eigen::Vector3d p_expected = h0.lin + m.total_mass() * m.gravity() * t;
    EXPECT_LT((h1.lin - p_expected).norm(), 1e-6 * p_expected.norm());
    EXPECT_LT((L1 - L0).norm(), 1e-6 * L0.norm());
    if (!gravity) {
      EXPECT_LT((h1.vector() - h0.vector()).norm(), 1e-6 * h0.vector().norm());
    }
    EXPECT_NEAR(s.q.segment<4>(3).norm(), 1.0, 1e-9);
  }
}
