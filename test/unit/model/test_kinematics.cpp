// Kinematics against central finite differences of the forward kinematics.
#include "test_util.hpp"

using testutil::fd_along;
using testutil::fd_jacobian;
using testutil::hyq_model;
using testutil::rel_err;

namespace {
constexpr int kConfigs = 20;
constexpr double kTol = 1e-6;  // relative
}  // namespace

TEST(Kinematics, FootJacobiansMatchFiniteDifferences) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(1);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    hm::compute_foot_jacobians(m, d, q);
    const Eigen::Matrix3d R0 = d.oMi[0].R;
    for (hm::Leg leg : hm::kAllLegs) {
      const int k = hm::leg_index(leg);
      const Eigen::MatrixXd J_fd = fd_jacobian(
          [&](const hm::ConfigVector& x) {
            hm::Data dd(m);
            hm::forward_kinematics(m, dd, x);
            return Eigen::VectorXd(dd.foot_pos_world[k]);
          },
          q);
      EXPECT_LT(rel_err(d.J_foot_world[k], J_fd), kTol) << hm::leg_name(leg);
      EXPECT_LT(rel_err(d.J_foot_base[k], R0.transpose() * J_fd), kTol) << hm::leg_name(leg);
      // Other legs' joints do not move this foot.
      for (int j = 0; j < hm::kNumJoints; ++j)
        if (j / 3 != k) {
          EXPECT_EQ(d.J_foot_world[k].col(hm::v_index_of_joint(j)).norm(), 0.0);
        }
    }
  }
}

TEST(Kinematics, FootJdotVMatchesFiniteDifferences) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(2);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    const hm::TangentVector v = testutil::random_velocity(rng, 2.0);
    hm::compute_foot_jacobians(m, d, q, v);
    for (hm::Leg leg : hm::kAllLegs) {
      const int k = hm::leg_index(leg);
      auto Jv = [&](const hm::ConfigVector& x, bool base) {
        hm::Data dd(m);
        hm::compute_foot_jacobians(m, dd, x);
        return Eigen::VectorXd((base ? dd.J_foot_base[k] : dd.J_foot_world[k]) * v);
      };
      // d/dt (J v) along the motion with constant v.
      const Eigen::MatrixXd jdv_w = fd_along([&](const hm::ConfigVector& x) { return Jv(x, false); }, q, v, 1e-5);
      const Eigen::MatrixXd jdv_b = fd_along([&](const hm::ConfigVector& x) { return Jv(x, true); }, q, v, 1e-5);
      EXPECT_LT(rel_err(d.foot_Jdot_v_world[k], jdv_w), kTol) << hm::leg_name(leg);
      EXPECT_LT(rel_err(d.foot_Jdot_v_base[k], jdv_b), kTol) << hm::leg_name(leg);
      // Velocity = J v = d/dt of the position; acceleration = 2nd difference of the position.
      auto pos = [&](const hm::ConfigVector& x) {
        hm::Data dd(m);
        hm::forward_kinematics(m, dd, x);
        return Eigen::VectorXd(dd.foot_pos_world[k]);
      };
      EXPECT_LT(rel_err(d.foot_vel_world[k], fd_along(pos, q, v, 1e-6)), kTol);
      EXPECT_LT(rel_err(d.foot_vel_base[k], d.oMi[0].R.transpose() * d.foot_vel_world[k]), 1e-12);
      const double h = 1e-4;
      const Eigen::VectorXd acc = (pos(hm::integrate(q, v, h)) - 2.0 * pos(q) + pos(hm::integrate(q, v, -h))) / (h * h);
      EXPECT_LT(rel_err(d.foot_Jdot_v_world[k], acc), 1e-5);
    }
  }
}

TEST(Kinematics, CenterOfMassJacobianAndJdotV) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(3);
  auto com = [&](const hm::ConfigVector& x) {
    hm::Data dd(m);
    hm::compute_center_of_mass(m, dd, x);
    return Eigen::VectorXd(dd.com);
  };
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    const hm::TangentVector v = testutil::random_velocity(rng, 2.0);
    hm::compute_center_of_mass(m, d, q, v);
    // Independent CoM: mass-weighted body CoMs.
    const testutil::BodyPoses p = testutil::body_poses(m, q);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 0; i < m.num_bodies(); ++i) c += m.body(i).inertia.m * p.com[i];
    EXPECT_LT((d.com - c / m.total_mass()).norm(), 1e-12);
    EXPECT_LT(rel_err(d.J_com, fd_jacobian(com, q)), kTol);
    EXPECT_LT(rel_err(d.com_vel, d.J_com * v), 1e-12);
    const Eigen::MatrixXd jdv = fd_along(
        [&](const hm::ConfigVector& x) {
          hm::Data dd(m);
          hm::compute_center_of_mass(m, dd, x);
          return Eigen::VectorXd(dd.J_com * v);
        },
        q, v, 1e-5);
    EXPECT_LT(rel_err(d.com_Jdot_v, jdv), kTol);
  }
}

TEST(Kinematics, LegJacobianAndLegForwardKinematics) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(4);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    hm::compute_foot_jacobians(m, d, q);
    for (hm::Leg leg : hm::kAllLegs) {
      const int k = hm::leg_index(leg);
      const Eigen::Vector3d ql = q.segment<3>(hm::q_index_of_joint(3 * k));
      EXPECT_LT((hm::leg_forward_kinematics(m, leg, ql) - d.foot_pos_base[k]).norm(), 1e-12);
      const hm::LegJacobian lj = hm::leg_jacobian(m, leg, ql);
      const hm::LegJacobian ljd = hm::leg_jacobian(d, leg);
      Eigen::Matrix3d fd;
      for (int c = 0; c < 3; ++c) {
        const double h = 1e-6;
        Eigen::Vector3d qp = ql, qm = ql;
        qp[c] += h;
        qm[c] -= h;
        fd.col(c) = (hm::leg_forward_kinematics(m, leg, qp) - hm::leg_forward_kinematics(m, leg, qm)) / (2 * h);
      }
      EXPECT_LT(rel_err(lj.J, fd), kTol);
      EXPECT_LT(rel_err(ljd.J, lj.J), 1e-12);
      // Condition measures against an SVD.
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(fd);
      const Eigen::Vector3d& s = svd.singularValues();
      EXPECT_NEAR(lj.inverse_condition, s[2] / s[0], 1e-6);
      EXPECT_NEAR(lj.manipulability, s.prod(), 1e-6);
      EXPECT_NEAR(ljd.inverse_condition, lj.inverse_condition, 1e-9);
    }
  }
  // A straight knee is singular; the home posture is well conditioned.
  const hm::LegJacobian straight = hm::leg_jacobian(m, hm::Leg::LF, Eigen::Vector3d(-0.2, 0.3, 0.0));
  EXPECT_LT(straight.inverse_condition, 1e-6);  // sqrt(eps) resolution of the J^T J eigenvalues
  EXPECT_LT(straight.manipulability, 1e-9);
  const hm::LegJacobian home = hm::leg_jacobian(m, hm::Leg::LF, hm::home_joint_positions().head<3>());
  EXPECT_GT(home.inverse_condition, 0.05);
}

TEST(Kinematics, FramesAndFeetAgree) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(5);
  const hm::ConfigVector q = testutil::random_config(rng);
  hm::forward_kinematics(m, d, q);
  hm::update_frame_placements(m, d);
  for (hm::Leg leg : hm::kAllLegs) {
    const hm::SE3& F = d.oMf[m.foot_frame(leg)];
    EXPECT_LT((F.p - d.foot_pos_world[hm::leg_index(leg)]).norm(), 1e-12);
    EXPECT_LT((F.R.transpose() * F.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_LT((d.oMf[m.frame_id("trunk")].p - q.head<3>()).norm(), 1e-12);
}

TEST(Kinematics, MomentumAgainstFiniteDifferenceBodyVelocities) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  std::mt19937 rng(6);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::random_config(rng);
    const hm::TangentVector v = testutil::random_velocity(rng, 2.0);
    hm::compute_center_of_mass(m, d, q, v);
    hm::momentum_from_kinematics(m, d);
    std::vector<Eigen::Vector3d> cdot, omega;
    testutil::fd_body_velocities(m, q, v, cdot, omega);
    const testutil::BodyPoses p = testutil::body_poses(m, q);
    const Eigen::Vector3d point(testutil::uniform(rng, -1, 1), testutil::uniform(rng, -1, 1), 0.0);
    Eigen::Vector3d lin = Eigen::Vector3d::Zero(), ang = Eigen::Vector3d::Zero();
    for (int i = 0; i < m.num_bodies(); ++i) {
      const double mi = m.body(i).inertia.m;
      lin += mi * cdot[i];
      ang += mi * (p.com[i] - point).cross(cdot[i]) + testutil::world_inertia_about_com(m, i, p.R[i]) * omega[i];
    }
    const hm::SpatialMomentum h = hm::momentum_about_point(d, point);
    EXPECT_LT(rel_err(h.linear, lin), kTol);
    EXPECT_LT(rel_err(h.angular, ang), kTol);
    EXPECT_LT(rel_err(h.linear, m.total_mass() * d.com_vel), 1e-12);
    // About an axis: invariant along the axis, equals u . L_point.
    const Eigen::Vector3d u = Eigen::Vector3d(1, 2, -0.5).normalized();
    const double La = hm::angular_momentum_about_axis(d, point, 3.0 * u);
    EXPECT_NEAR(La, u.dot(ang), kTol * ang.norm());
    EXPECT_NEAR(hm::angular_momentum_about_axis(d, point + 0.7 * u, u), La, 1e-9 * (1 + std::abs(La)));
    // Centroidal: about the CoM.
    EXPECT_LT((hm::centroidal_momentum(d).angular - hm::momentum_about_point(d, d.com).angular).norm(), 1e-12);
  }
}
