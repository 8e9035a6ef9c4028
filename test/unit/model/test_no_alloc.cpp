// The hot calls do not allocate (allocations counted by test/support/alloc_counter.hpp).
#include <vector>

#include "alloc_counter.hpp"
#include "test_util.hpp"

using hyq::test::AllocationCount;

TEST(NoAllocation, CountersWork) {
  HYQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  AllocationCount c;
  auto* p = new std::vector<int>(100);
  Eigen::VectorXd x(1000);
  x.setZero();
  delete p;
  EXPECT_GE(c.news(), 1);
  EXPECT_GE(c.mallocs(), 3);
}

TEST(NoAllocation, HotCalls) {
  HYQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  const hm::Model& m = testutil::hyq_model();
  hm::Data d(m);
  std::mt19937 rng(40);
  const hm::ConfigVector q = testutil::random_config(rng);
  const hm::TangentVector v = testutil::random_velocity(rng);
  const hm::TangentVector a = testutil::random_velocity(rng);
  const hm::StanceSet stance{true, false, false, true};
  hm::GravityCompensation gc;
  const Eigen::Vector3d target = hm::leg_forward_kinematics(m, hm::Leg::LF, hm::home_joint_positions().head<3>());
  double sink = 0.0;

  AllocationCount c;
  hm::forward_kinematics(m, d, q);
  hm::forward_kinematics(m, d, q, v);
  hm::update_frame_placements(m, d);
  hm::compute_foot_jacobians(m, d, q);
  hm::compute_foot_jacobians(m, d, q, v);
  sink += hm::leg_jacobian(d, hm::Leg::RH).inverse_condition;
  sink += hm::leg_jacobian(m, hm::Leg::LH, Eigen::Vector3d(0.1, 0.2, 0.3)).manipulability;
  sink += hm::leg_forward_kinematics(m, hm::Leg::RF, Eigen::Vector3d(0.1, 0.2, -0.3)).x();
  hm::compute_center_of_mass(m, d, q);
  hm::compute_center_of_mass(m, d, q, v);
  hm::compute_momentum(m, d, q, v);
  sink += hm::momentum_about_point(d, Eigen::Vector3d(1, 2, 3)).angular.x();
  sink += hm::centroidal_momentum(d).angular.y();
  sink += hm::angular_momentum_about_axis(d, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 1, 1));
  sink += hm::crba(m, d, q)(3, 4);
  sink += hm::rnea(m, d, q, v, a)[7];
  sink += hm::non_linear_effects(m, d, q, v)[8];
  sink += hm::compute_generalized_gravity(m, d, q)[9];
  sink += hm::joint_gravity_torques(m, d, q)[0];
  sink += hm::forward_dynamics(m, d, q, v, a)[10];
  hm::compute_all_terms(m, d, q, v);
  sink += hm::kinetic_energy(m, d, q, v) + hm::potential_energy(m, d, q);
  hm::compute_gravity_compensation(m, d, q, stance, gc);
  sink += gc.tau[3];
  const hm::LegIkResult ik = hm::leg_inverse_kinematics(m, hm::Leg::LF, target);
  sink += ik.q[1];
  sink += hm::leg_inverse_kinematics(m, hm::Leg::LF, Eigen::Vector3d(3, 0, 0), ik.q).q[0];
  sink += hm::integrate(q, v, 0.01)[3];
  sink += hm::configuration_derivative(q, v)[4];
  const long news = c.news(), mallocs = c.mallocs();

  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
  EXPECT_TRUE(std::isfinite(sink));
}
