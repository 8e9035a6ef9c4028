// Gravity compensation over 4 and 2 (diagonal) stance feet, checked through
// the dynamics: with tau and the foot forces the robot stays at rest.
#include "test_util.hpp"

using testutil::hyqModel;

namespace {

hm::ConfigVector homeConfig() {
  return hm::makeConfiguration(Eigen::Vector3d(0, 0, 0.6), Eigen::Quaterniond::Identity(), hm::homeJointPositions());
}

/// Generalized forces of the compensation: [0; tau] + sum_i J_i^T lambda_i.
hm::TangentVector generalizedForces(hm::Data& d, const hm::GravityCompensation& gc, const hm::StanceSet& st) {
  hm::TangentVector f = hm::TangentVector::Zero();
  f.tail<hm::kNumJoints>() = gc.tau;
  for (int k = 0; k < hm::kNumLegs; ++k)
    if (st[k]) f += d.J_foot_world[k].transpose() * gc.foot_force[k];
  return f;
}

void expectStatic(const hm::Model& m, const hm::ConfigVector& q, const hm::StanceSet& st) {
  hm::Data d(m);
  hm::GravityCompensation gc;
  hm::computeGravityCompensation(m, d, q, st, gc);
  EXPECT_TRUE(gc.balanced) << gc.residual.transpose();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < hm::kNumLegs; ++k) {
    if (st[k]) {
      sum += gc.foot_force[k];
    } else {
      EXPECT_EQ(gc.foot_force[k].norm(), 0.0);
    }
  }
  const double W = m.totalMass() * 9.81;
  EXPECT_LT((sum - Eigen::Vector3d(0, 0, W)).norm(), 1e-9 * W) << sum.transpose();
  // Through the dynamics: M qdd = [0; tau] + J_c^T lambda - g  ->  qdd = 0.
  hm::computeFootJacobians(m, d, q);
  const hm::TangentVector f = generalizedForces(d, gc, st);
  const hm::TangentVector g = hm::computeGeneralizedGravity(m, d, q);
  EXPECT_LT((f - g).norm(), 1e-9 * g.norm());
  const hm::TangentVector qdd = hm::forwardDynamics(m, d, q, hm::TangentVector::Zero(), f);
  EXPECT_LT(qdd.norm(), 1e-8) << qdd.transpose();
  // Without the compensation the robot would fall.
  EXPECT_GT(hm::forwardDynamics(m, d, q, hm::TangentVector::Zero(), hm::TangentVector::Zero()).norm(), 1.0);
}

/// Move the `moving` foot (with IK) so that the CoM lies over the line between
/// the two stance feet.
hm::ConfigVector comOverDiagonal(const hm::Model& m, hm::ConfigVector q, hm::Leg fixed, hm::Leg moving) {
  hm::Data d(m);
  const int a = hm::legIndex(fixed), b = hm::legIndex(moving);
  for (int it = 0; it < 50; ++it) {
    hm::computeCenterOfMass(m, d, q);
    const Eigen::Vector2d pa = d.foot_pos_world[a].head<2>(), pb = d.foot_pos_world[b].head<2>();
    const Eigen::Vector2d u = (d.com.head<2>() - pa).normalized();
    Eigen::Vector3d target = d.foot_pos_world[b];
    target.head<2>() = pa + u * (pb - pa).norm();
    const Eigen::Vector3d target_base = d.oMi[0].actInv(target);
    const int j0 = hm::qIndexOfJoint(3 * b);
    const hm::LegIkResult ik = hm::legInverseKinematics(m, moving, target_base, q.segment<3>(j0));
    EXPECT_TRUE(ik.ok()) << hm::describe(m, moving, ik);
    q.segment<3>(j0) = ik.q;
  }
  hm::computeCenterOfMass(m, d, q);
  const Eigen::Vector2d e = (d.foot_pos_world[b] - d.foot_pos_world[a]).head<2>().normalized();
  const Eigen::Vector2d r = (d.com - d.foot_pos_world[a]).head<2>();
  EXPECT_LT(std::abs(e.x() * r.y() - e.y() * r.x()), 1e-12);
  return q;
}

}  // namespace

TEST(GravityCompensation, FourFeetHome) { expectStatic(hyqModel(), homeConfig(), {true, true, true, true}); }

TEST(GravityCompensation, FourFeetRandomPostures) {
  std::mt19937 rng(20);
  for (int n = 0; n < 20; ++n) {
    hm::ConfigVector q = homeConfig();
    q.tail<hm::kNumJoints>() += 0.3 * testutil::randomVelocity(rng).tail<hm::kNumJoints>();
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.2, Eigen::Vector3d(testutil::uniform(rng, -1, 1),
                                                                          testutil::uniform(rng, -1, 1), 0.3)
                                                             .normalized()));
    q.segment<4>(3) << tilt.w(), tilt.x(), tilt.y(), tilt.z();
    expectStatic(hyqModel(), q, {true, true, true, true});
  }
}

TEST(GravityCompensation, TwoDiagonalFeetWithComOverTheSupportLine) {
  const hm::Model& m = hyqModel();
  expectStatic(m, comOverDiagonal(m, homeConfig(), hm::Leg::LF, hm::Leg::RH), {true, false, false, true});
  expectStatic(m, comOverDiagonal(m, homeConfig(), hm::Leg::RF, hm::Leg::LH), {false, true, true, false});
}

TEST(GravityCompensation, TwoFeetWithComOffTheLineLeavesOnlyTheMomentAboutTheLine) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  const hm::ConfigVector q = homeConfig();
  const hm::StanceSet st{true, false, false, true};
  hm::GravityCompensation gc;
  hm::computeGravityCompensation(m, d, q, st, gc);
  hm::computeCenterOfMass(m, d, q);
  const double W = m.totalMass() * 9.81;
  EXPECT_LT((gc.foot_force[0] + gc.foot_force[3] - Eigen::Vector3d(0, 0, W)).norm(), 1e-9 * W);
  const Eigen::Vector3d u = (d.foot_pos_world[3] - d.foot_pos_world[0]).normalized();
  const Eigen::Vector3d p_ref = 0.5 * (d.foot_pos_world[0] + d.foot_pos_world[3]);
  EXPECT_LT((gc.reference_point - p_ref).norm(), 1e-12);
  // Moment the feet would have to supply about p_ref, and its part along the line.
  const Eigen::Vector3d N = -(d.com - p_ref).cross(m.totalMass() * m.gravity());
  EXPECT_LT(gc.residual.head<3>().norm(), 1e-9 * W);
  EXPECT_LT((gc.residual.tail<3>() - u * u.dot(N)).norm(), 1e-9 * W);
  EXPECT_GT(std::abs(u.dot(N)), 1e-3);  // the home CoM is a few mm off the diagonal
  EXPECT_FALSE(gc.balanced);
}

TEST(GravityCompensation, NoStanceGivesPlainGravityTorques) {
  const hm::Model& m = hyqModel();
  hm::Data d(m);
  hm::GravityCompensation gc;
  hm::computeGravityCompensation(m, d, homeConfig(), {false, false, false, false}, gc);
  EXPECT_EQ(gc.num_stance, 0);
  EXPECT_LT((gc.tau - hm::jointGravityTorques(m, d, homeConfig())).norm(), 1e-12);
  EXPECT_FALSE(gc.balanced);
}
