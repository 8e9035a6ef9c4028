// Kinematics against central finite differences of the forward kinematics.
#include "test_util.hpp"

using testutil::fdAlong;
using testutil::fdJacobian;
using testutil::hyqModel;
using testutil::relErr;

namespace {
constexpr int kConfigs = 20;
constexpr double kTol = 1e-6;  // relative
}  // namespace

TEST(Kinematics, FootJacobiansMatchFiniteDifferences) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  std::mt19937 rng(1);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::randomConfig(rng);
    hm::computeFootJacobians(m, d, q);
    const Eigen::Matrix3d R0 = d.oMi[0].R;
    for (hm::Leg leg : hm::kAllLegs) {
      const int k = hm::legIndex(leg);
      const Eigen::MatrixXd J_fd = fdJacobian(
          [&](const hm::ConfigVector& x) {
            hm::Data dd(m);
            hm::forwardKinematics(m, dd, x);
            return Eigen::VectorXd(dd.foot_pos_world[k]);
          },
          q);
      EXPECT_LT(relErr(d.J_foot_world[k], J_fd), kTol) << hm::legName(leg);
      EXPECT_LT(relErr(d.J_foot_base[k], R0.transpose() * J_fd), kTol) << hm::legName(leg);
      // Other legs' joints do not move this foot.
      for (int j = 0; j < hm::kNumJoints; ++j)
        if (j / 3 != k) {
          EXPECT_EQ(d.J_foot_world[k].col(hm::vIndexOfJoint(j)).norm(), 0.0);
        }
    }
  }
}

TEST(Kinematics, FootJdotVMatchesFiniteDifferences) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  std::mt19937 rng(2);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::randomConfig(rng);
    const hm::TangentVector v = testutil::randomVelocity(rng, 2.0);
    hm::computeFootJacobians(m, d, q, v);
    for (hm::Leg leg : hm::kAllLegs) {
      const int k = hm::legIndex(leg);
      auto Jv = [&](const hm::ConfigVector& x, bool base) {
        hm::Data dd(m);
        hm::computeFootJacobians(m, dd, x);
        return Eigen::VectorXd((base ? dd.J_foot_base[k] : dd.J_foot_world[k]) * v);
      };
      // d/dt (J v) along the motion with constant v.
      const Eigen::MatrixXd jdv_w = fdAlong([&](const hm::ConfigVector& x) { return Jv(x, false); }, q, v, 1e-5);
      const Eigen::MatrixXd jdv_b = fdAlong([&](const hm::ConfigVector& x) { return Jv(x, true); }, q, v, 1e-5);
      EXPECT_LT(relErr(d.foot_Jdot_v_world[k], jdv_w), kTol) << hm::legName(leg);
      EXPECT_LT(relErr(d.foot_Jdot_v_base[k], jdv_b), kTol) << hm::legName(leg);
      // Velocity = J v = d/dt of the position; acceleration = 2nd difference of the position.
      auto pos = [&](const hm::ConfigVector& x) {
        hm::Data dd(m);
        hm::forwardKinematics(m, dd, x);
        return Eigen::VectorXd(dd.foot_pos_world[k]);
      };
      EXPECT_LT(relErr(d.foot_vel_world[k], fdAlong(pos, q, v, 1e-6)), kTol);
      EXPECT_LT(relErr(d.foot_vel_base[k], d.oMi[0].R.transpose() * d.foot_vel_world[k]), 1e-12);
      const double h = 1e-4;
      const Eigen::VectorXd acc =
          (pos(hm::integrate(q, v, h)) - 2.0 * pos(q) + pos(hm::integrate(q, v, -h))) / (h * h);
      EXPECT_LT(relErr(d.foot_Jdot_v_world[k], acc), 1e-5);
    }
  }
}

TEST(Kinematics, CenterOfMassJacobianAndJdotV) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  std::mt19937 rng(3);
  auto com = [&](const hm::ConfigVector& x) {
    hm::Data dd(m);
    hm::computeCenterOfMass(m, dd, x);
    return Eigen::VectorXd(dd.com);
  };
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::randomConfig(rng);
    const hm::TangentVector v = testutil::randomVelocity(rng, 2.0);
    hm::computeCenterOfMass(m, d, q, v);
    // Independent CoM: mass-weighted body CoMs.
    const testutil::BodyPoses p = testutil::bodyPoses(m, q);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 0; i < m.numBodies(); ++i) c += m.body(i).inertia.m * p.com[i];
    EXPECT_LT((d.com - c / m.totalMass()).norm(), 1e-12);
    EXPECT_LT(relErr(d.J_com, fdJacobian(com, q)), kTol);
    EXPECT_LT(relErr(d.com_vel, d.J_com * v), 1e-12);
    const Eigen::MatrixXd jdv = fdAlong(
        [&](const hm::ConfigVector& x) {
          hm::Data dd(m);
          hm::computeCenterOfMass(m, dd, x);
          return Eigen::VectorXd(dd.J_com * v);
        },
        q, v, 1e-5);
    EXPECT_LT(relErr(d.com_Jdot_v, jdv), kTol);
  }
}

TEST(Kinematics, LegJacobianAndLegForwardKinematics) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  std::mt19937 rng(4);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::randomConfig(rng);
    hm::computeFootJacobians(m, d, q);
    for (hm::Leg leg : hm::kAllLegs) {
      const int k = hm::legIndex(leg);
      const Eigen::Vector3d ql = q.segment<3>(hm::qIndexOfJoint(3 * k));
      EXPECT_LT((hm::legForwardKinematics(m, leg, ql) - d.foot_pos_base[k]).norm(), 1e-12);
      const hm::LegJacobian lj = hm::legJacobian(m, leg, ql);
      const hm::LegJacobian ljd = hm::legJacobian(d, leg);
      Eigen::Matrix3d fd;
      for (int c = 0; c < 3; ++c) {
        const double h = 1e-6;
        Eigen::Vector3d qp = ql, qm = ql;
        qp[c] += h;
        qm[c] -= h;
        fd.col(c) = (hm::legForwardKinematics(m, leg, qp) - hm::legForwardKinematics(m, leg, qm)) / (2 * h);
      }
      EXPECT_LT(relErr(lj.J, fd), kTol);
      EXPECT_LT(relErr(ljd.J, lj.J), 1e-12);
      // Condition measures against an SVD.
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(fd);
      const Eigen::Vector3d s = svd.singularValues();
      EXPECT_NEAR(lj.inverse_condition, s[2] / s[0], 1e-6);
      EXPECT_NEAR(lj.manipulability, s.prod(), 1e-6);
      EXPECT_NEAR(ljd.inverse_condition, lj.inverse_condition, 1e-9);
    }
  }
  // A straight knee is singular; the home posture is well conditioned.
  const hm::LegJacobian straight = hm::legJacobian(m, hm::Leg::LF, Eigen::Vector3d(-0.2, 0.3, 0.0));
  EXPECT_LT(straight.inverse_condition, 1e-6);  // sqrt(eps) resolution of the J^T J eigenvalues
  EXPECT_LT(straight.manipulability, 1e-9);
  const hm::LegJacobian home = hm::legJacobian(m, hm::Leg::LF, hm::homeJointPositions().head<3>());
  EXPECT_GT(home.inverse_condition, 0.05);
}

TEST(Kinematics, FramesAndFeetAgree) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  std::mt19937 rng(5);
  const hm::ConfigVector q = testutil::randomConfig(rng);
  hm::forwardKinematics(m, d, q);
  hm::updateFramePlacements(m, d);
  for (hm::Leg leg : hm::kAllLegs) {
    const hm::SE3& F = d.oMf[m.footFrame(leg)];
    EXPECT_LT((F.p - d.foot_pos_world[hm::legIndex(leg)]).norm(), 1e-12);
    EXPECT_LT((F.R.transpose() * F.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_LT((d.oMf[m.frameId("trunk")].p - q.head<3>()).norm(), 1e-12);
}

TEST(Kinematics, MomentumAgainstFiniteDifferenceBodyVelocities) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  std::mt19937 rng(6);
  for (int n = 0; n < kConfigs; ++n) {
    const hm::ConfigVector q = testutil::randomConfig(rng);
    const hm::TangentVector v = testutil::randomVelocity(rng, 2.0);
    hm::computeCenterOfMass(m, d, q, v);
    hm::momentumFromKinematics(m, d);
    std::vector<Eigen::Vector3d> cdot, omega;
    testutil::fdBodyVelocities(m, q, v, cdot, omega);
    const testutil::BodyPoses p = testutil::bodyPoses(m, q);
    const Eigen::Vector3d point(testutil::uniform(rng, -1, 1), testutil::uniform(rng, -1, 1), 0.0);
    Eigen::Vector3d lin = Eigen::Vector3d::Zero(), ang = Eigen::Vector3d::Zero();
    for (int i = 0; i < m.numBodies(); ++i) {
      const double mi = m.body(i).inertia.m;
      lin += mi * cdot[i];
      ang += mi * (p.com[i] - point).cross(cdot[i]) + testutil::worldInertiaAboutCom(m, i, p.R[i]) * omega[i];
    }
    const hm::SpatialMomentum h = hm::momentumAboutPoint(d, point);
    EXPECT_LT(relErr(h.linear, lin), kTol);
    EXPECT_LT(relErr(h.angular, ang), kTol);
    EXPECT_LT(relErr(h.linear, m.totalMass() * d.com_vel), 1e-12);
    // About an axis: invariant along the axis, equals u . L_point.
    const Eigen::Vector3d u = Eigen::Vector3d(1, 2, -0.5).normalized();
    const double La = hm::angularMomentumAboutAxis(d, point, 3.0 * u);
    EXPECT_NEAR(La, u.dot(ang), kTol * ang.norm());
    EXPECT_NEAR(hm::angularMomentumAboutAxis(d, point + 0.7 * u, u), La, 1e-9 * (1 + std::abs(La)));
    // Centroidal: about the CoM.
    EXPECT_LT((hm::centroidalMomentum(d).angular - hm::momentumAboutPoint(d, d.com).angular).norm(), 1e-12);
  }
}
