// Gravity compensation over 4 and 2 (diagonal) stance feet, checked through
// the dynamics: with tau and the foot forces the robot stays at rest.
#include "test_util.hpp"

using testutil::hyq_model;

namespace {

hm::ConfigVector home_config() {
  return hm::make_configuration(Eigen::Vector3d(0, 0, 0.6), Eigen::Quaterniond::Identity(), hm::home_joint_positions());
}

/// Generalized forces of the compensation: [0; tau] + sum_i J_i^T lambda_i.
hm::TangentVector generalized_forces(hm::Data& d, const hm::GravityCompensation& gc, const hm::StanceSet& st) {
  hm::TangentVector f = hm::TangentVector::Zero();
  f.tail<hm::kNumJoints>() = gc.tau;
  for (int k = 0; k < hm::kNumLegs; ++k)
    if (st[k]) f += d.J_foot_world[k].transpose() * gc.foot_force[k];
  return f;
}

void expect_static(const hm::Model& m, const hm::ConfigVector& q, const hm::StanceSet& st) {
  hm::Data d(m);
  hm::GravityCompensation gc;
  hm::compute_gravity_compensation(m, d, q, st, gc);
  EXPECT_TRUE(gc.balanced) << gc.residual.transpose();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < hm::kNumLegs; ++k) {
    if (st[k]) {
      sum += gc.foot_force[k];
    } else {
      EXPECT_EQ(gc.foot_force[k].norm(), 0.0);
    }
  }
  const double W = m.total_mass() * 9.81;
  EXPECT_LT((sum - Eigen::Vector3d(0, 0, W)).norm(), 1e-9 * W) << sum.transpose();
  // Through the dynamics: M qdd = [0; tau] + J_c^T lambda - g  ->  qdd = 0.
  hm::compute_foot_jacobians(m, d, q);
  const hm::TangentVector f = generalized_forces(d, gc, st);
  const hm::TangentVector g = hm::compute_generalized_gravity(m, d, q);
  EXPECT_LT((f - g).norm(), 1e-9 * g.norm());
  const hm::TangentVector qdd = hm::forward_dynamics(m, d, q, hm::TangentVector::Zero(), f);
  EXPECT_LT(qdd.norm(), 1e-8) << qdd.transpose();
  // Without the compensation the robot would fall.
  EXPECT_GT(hm::forward_dynamics(m, d, q, hm::TangentVector::Zero(), hm::TangentVector::Zero()).norm(), 1.0);
}

/// Move the `moving` foot (with IK) so that the CoM lies over the line between
/// the two stance feet.
hm::ConfigVector com_over_diagonal(const hm::Model& m, hm::ConfigVector q, hm::Leg fixed, hm::Leg moving) {
  hm::Data d(m);
  const int a = hm::leg_index(fixed), b = hm::leg_index(moving);
  for (int it = 0; it < 50; ++it) {
    hm::compute_center_of_mass(m, d, q);
    const Eigen::Vector2d pa = d.foot_pos_world[a].head<2>(), pb = d.foot_pos_world[b].head<2>();
    const Eigen::Vector2d u = (d.com.head<2>() - pa).normalized();
    Eigen::Vector3d target = d.foot_pos_world[b];
    target.head<2>() = pa + u * (pb - pa).norm();
    const Eigen::Vector3d target_base = d.oMi[0].act_inv(target);
    const int j0 = hm::q_index_of_joint(3 * b);
    const hm::LegIkResult ik = hm::leg_inverse_kinematics(m, moving, target_base, q.segment<3>(j0));
    EXPECT_TRUE(ik.ok()) << hm::describe(m, moving, ik);
    q.segment<3>(j0) = ik.q;
  }
  hm::compute_center_of_mass(m, d, q);
  const Eigen::Vector2d e = (d.foot_pos_world[b] - d.foot_pos_world[a]).head<2>().normalized();
  const Eigen::Vector2d r = (d.com - d.foot_pos_world[a]).head<2>();
  EXPECT_LT(std::abs(e.x() * r.y() - e.y() * r.x()), 1e-12);
  return q;
}

}  // namespace

TEST(GravityCompensation, FourFeetHome) { expect_static(hyq_model(), home_config(), {true, true, true, true}); }

TEST(GravityCompensation, FourFeetRandomPostures) {
  std::mt19937 rng(20);
  for (int n = 0; n < 20; ++n) {
    hm::ConfigVector q = home_config();
    q.tail<hm::kNumJoints>() += 0.3 * testutil::random_velocity(rng).tail<hm::kNumJoints>();
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(
        0.2, Eigen::Vector3d(testutil::uniform(rng, -1, 1), testutil::uniform(rng, -1, 1), 0.3).normalized()));
    q.segment<4>(3) << tilt.w(), tilt.x(), tilt.y(), tilt.z();
    expect_static(hyq_model(), q, {true, true, true, true});
  }
}

TEST(GravityCompensation, TwoDiagonalFeetWithComOverTheSupportLine) {
  const hm::Model& m = hyq_model();
  expect_static(m, com_over_diagonal(m, home_config(), hm::Leg::LF, hm::Leg::RH), {true, false, false, true});
  expect_static(m, com_over_diagonal(m, home_config(), hm::Leg::RF, hm::Leg::LH), {false, true, true, false});
}

TEST(GravityCompensation, TwoFeetWithComOffTheLineLeavesOnlyTheMomentAboutTheLine) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  const hm::ConfigVector q = home_config();
  const hm::StanceSet st{true, false, false, true};
  hm::GravityCompensation gc;
  hm::compute_gravity_compensation(m, d, q, st, gc);
  hm::compute_center_of_mass(m, d, q);
  const double W = m.total_mass() * 9.81;
  EXPECT_LT((gc.foot_force[0] + gc.foot_force[3] - Eigen::Vector3d(0, 0, W)).norm(), 1e-9 * W);
  const Eigen::Vector3d u = (d.foot_pos_world[3] - d.foot_pos_world[0]).normalized();
  const Eigen::Vector3d p_ref = 0.5 * (d.foot_pos_world[0] + d.foot_pos_world[3]);
  EXPECT_LT((gc.reference_point - p_ref).norm(), 1e-12);
  // Moment the feet would have to supply about p_ref, and its part along the line.
  const Eigen::Vector3d N = -(d.com - p_ref).cross(m.total_mass() * m.gravity());
  EXPECT_LT(gc.residual.head<3>().norm(), 1e-9 * W);
  EXPECT_LT((gc.residual.tail<3>() - u * u.dot(N)).norm(), 1e-9 * W);
  EXPECT_GT(std::abs(u.dot(N)), 1e-3);  // the home CoM is a few mm off the diagonal
  EXPECT_FALSE(gc.balanced);
}

TEST(GravityCompensation, NoStanceGivesPlainGravityTorques) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::GravityCompensation gc;
  hm::compute_gravity_compensation(m, d, home_config(), {false, false, false, false}, gc);
  EXPECT_EQ(gc.num_stance, 0);
  EXPECT_LT((gc.tau - hm::joint_gravity_torques(m, d, home_config())).norm(), 1e-12);
  EXPECT_FALSE(gc.balanced);
}
