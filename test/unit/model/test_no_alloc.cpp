// The hot calls do not allocate (allocations counted by test/support/alloc_counter.hpp).
#include <vector>

#include "alloc_counter.hpp"
#include "test_util.hpp"

using hyq::test::AllocationCount;

TEST(NoAllocation, CountersWork) {
  AllocationCount c;
  auto* p = new std::vector<int>(100);
  Eigen::VectorXd x(1000);
  x.setZero();
  delete p;
  EXPECT_GE(c.news(), 1);
  EXPECT_GE(c.mallocs(), 3);
}

TEST(NoAllocation, HotCalls) {
  const hm::Model& m = testutil::hyqModel();
  hm::Data d(m);
  std::mt19937 rng(40);
  const hm::ConfigVector q = testutil::randomConfig(rng);
  const hm::TangentVector v = testutil::randomVelocity(rng);
  const hm::TangentVector a = testutil::randomVelocity(rng);
  const hm::StanceSet stance{true, false, false, true};
  hm::GravityCompensation gc;
  const Eigen::Vector3d target = hm::legForwardKinematics(m, hm::Leg::LF, hm::homeJointPositions().head<3>());
  double sink = 0.0;

  AllocationCount c;
  hm::forwardKinematics(m, d, q);
  hm::forwardKinematics(m, d, q, v);
  hm::updateFramePlacements(m, d);
  hm::computeFootJacobians(m, d, q);
  hm::computeFootJacobians(m, d, q, v);
  sink += hm::legJacobian(d, hm::Leg::RH).inverse_condition;
  sink += hm::legJacobian(m, hm::Leg::LH, Eigen::Vector3d(0.1, 0.2, 0.3)).manipulability;
  sink += hm::legForwardKinematics(m, hm::Leg::RF, Eigen::Vector3d(0.1, 0.2, -0.3)).x();
  hm::computeCenterOfMass(m, d, q);
  hm::computeCenterOfMass(m, d, q, v);
  hm::computeMomentum(m, d, q, v);
  sink += hm::momentumAboutPoint(d, Eigen::Vector3d(1, 2, 3)).angular.x();
  sink += hm::centroidalMomentum(d).angular.y();
  sink += hm::angularMomentumAboutAxis(d, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 1, 1));
  sink += hm::crba(m, d, q)(3, 4);
  sink += hm::rnea(m, d, q, v, a)[7];
  sink += hm::nonLinearEffects(m, d, q, v)[8];
  sink += hm::computeGeneralizedGravity(m, d, q)[9];
  sink += hm::jointGravityTorques(m, d, q)[0];
  sink += hm::forwardDynamics(m, d, q, v, a)[10];
  hm::computeAllTerms(m, d, q, v);
  sink += hm::kineticEnergy(m, d, q, v) + hm::potentialEnergy(m, d, q);
  hm::computeGravityCompensation(m, d, q, stance, gc);
  sink += gc.tau[3];
  const hm::LegIkResult ik = hm::legInverseKinematics(m, hm::Leg::LF, target);
  sink += ik.q[1];
  sink += hm::legInverseKinematics(m, hm::Leg::LF, Eigen::Vector3d(3, 0, 0), ik.q).q[0];
  sink += hm::integrate(q, v, 0.01)[3];
  sink += hm::configurationDerivative(q, v)[4];
  const long news = c.news(), mallocs = c.mallocs();

  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
  EXPECT_TRUE(std::isfinite(sink));
}
