// The rigid-body model (hyq_model forward_dynamics) against the simulator
// (ODE): for the robot in the air, the model's joint accelerations agree
// with the simulator's one-step finite-difference accelerations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "hyq/model/hyq_model.hpp"
#include "sim_test_util.hpp"

namespace hm = hyq::model;
using hyq::sim::SimParams;
using hyq::sim::SimWorld;

namespace {

struct Comparison {
  double worst_relative = 0;  // max over trials of |qdd_model - qdd_sim| / |qdd_model|
  double mean_relative = 0;
  double qdd_norm_min = 1e300;
};

// The model's state from the simulator's: v is [base linear velocity of the
// base origin, base angular velocity] in BASE coordinates, then joint rates.
void model_state(const hyq::sim::WorldState& s, hm::ConfigVector& q, hm::TangentVector& v) {
  const hm::JointVector qj = s.q;
  q = hm::make_configuration(s.base_position, s.base_orientation, qj);
  const Eigen::Matrix3d R = s.base_orientation.toRotationMatrix();
  v.head<3>() = R.transpose() * s.base_linear_velocity;
  v.segment<3>(3) = R.transpose() * s.base_angular_velocity;
  v.tail<12>() = s.qd;
}

// spin_up_s: time of random torques from rest before the compared step (0:
// compare at rest). with_damping: add the simulator's joint damping to the
// model's torques (false only to show that the comparison sees it).
Comparison compare(int trials, double dt, unsigned seed, double spin_up_s = 2e-3, bool with_damping = true) {
  const hm::Model model = hm::Model::from_urdf_file(HYQ_URDF);
  hm::Data data(model);
  SimParams p;
  p.dt = dt;
  p.substeps = 1;
  SimWorld w(simtest::robot(), p);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Comparison c;
  for (int t = 0; t < trials; ++t) {
    // random angles 0.15 rad inside the limits (the stops never act), at rest, high in the air
    w.reset(
        simtest::posture(Eigen::Vector3d(0, 0, 50.0), simtest::random_q(rng, 0.15), simtest::random_orientation(rng)));
    // small random joint velocities: a few steps of random torques from rest
    Eigen::VectorXd spin(12);
    for (int j = 0; j < 12; ++j) spin[j] = 5.0 * u(rng);
    const int n_spin = static_cast<int>(std::lround(spin_up_s / dt));
    for (int k = 0; k < n_spin; ++k) w.step(spin);
    const hyq::sim::WorldState before = w.state();
    // random torques, then one step
    Eigen::VectorXd tau(12);
    for (int j = 0; j < 12; ++j) tau[j] = 30.0 * u(rng);
    w.step(tau);
    const Eigen::VectorXd qdd_sim = w.last_qdd();

    hm::ConfigVector q;
    hm::TangentVector v;
    model_state(before, q, v);
    hm::TangentVector tau_m = hm::TangentVector::Zero();
    // the simulator adds the URDF's viscous damping (0.1 N m s/rad), evaluated at the step's start
    for (int j = 0; j < 12; ++j)
      tau_m[6 + j] = tau[j] - (with_damping ? 1.0 : 0.0) *
                                  simtest::robot().joints[static_cast<std::size_t>(j)].damping * before.qd[j];
    const hm::TangentVector qdd_model = hm::forward_dynamics(model, data, q, v, tau_m);
    const Eigen::VectorXd qj_model = qdd_model.tail<12>();
    const double rel = (qj_model - qdd_sim).norm() / qj_model.norm();
    c.worst_relative = std::max(c.worst_relative, rel);
    c.mean_relative += rel / trials;
    c.qdd_norm_min = std::min(c.qdd_norm_min, qj_model.norm());
  }
  return c;
}

}  // namespace

// Measured (50 trials; joint rates up to ~1 rad/s after 2 ms of random
// torques; |qdd| ~ 1e3 rad/s^2): worst relative error 3.8e-6 at dt 1e-4
// (printed by the test), 1.0e-5 at dt 1e-3. Where it comes from (checked
// with a private copy of sim_world.cpp): from rest it is ODE's global
// constraint softness, dWorldSetCFM(1e-10), which enters as CFM/dt (2.4e-6
// at dt 1e-4, 2.3e-7 at dt 1e-3; 2.4e-8 with CFM 1e-12); with joints moving
// a velocity-dependent part of ODE's step (semi-implicit Euler, velocity-
// level constraints, implicit gyroscopic term) of a few 1e-6 remains. The
// tolerance, 1e-4, is ~10x the worst measurement and 400x below the effect
// of leaving out the joint damping (checked below).
constexpr double kTolerance = 1e-4;

TEST(ModelVsSim, JointAccelerationsAgreeInTheAir) {
  const Comparison c = compare(50, 1e-4, 2024);
  std::printf("model vs ODE, dt 1e-4: worst relative error %.3g, mean %.3g (|qdd| >= %.3g rad/s^2)\n", c.worst_relative,
              c.mean_relative, c.qdd_norm_min);
  EXPECT_LT(c.worst_relative, kTolerance);
}

TEST(ModelVsSim, JointAccelerationsAgreeAtRest) {
  const Comparison c = compare(20, 1e-4, 99, 0.0);  // zero velocities: no velocity terms at all
  std::printf("model vs ODE at rest, dt 1e-4: worst relative error %.3g\n", c.worst_relative);
  EXPECT_LT(c.worst_relative, kTolerance);
}

TEST(ModelVsSim, LeavingOutTheDampingIsDetected) {
  // joint rates of ~1-5 rad/s: the 0.1 N m s/rad damping is ~1e-3 of the torques
  const Comparison c = compare(20, 1e-4, 2024, 20e-3, false);
  std::printf("model vs ODE without the damping term: worst relative error %.3g\n", c.worst_relative);
  EXPECT_GT(c.worst_relative, 10 * kTolerance);
}

TEST(ModelVsSim, JointAccelerationsAgreeAtTheDefaultControlPeriod) {
  const Comparison c = compare(20, 1e-3, 7);  // SimParams' default 1 ms
  std::printf("model vs ODE, dt 1e-3: worst relative error %.3g\n", c.worst_relative);
  EXPECT_LT(c.worst_relative, kTolerance);
}

TEST(ModelVsSim, TheFeetHaveTheSameRadius) {
  // The model's foot radius (the scenario runner's, for the bridge's contacts)
  // is the sphere the simulator collides with.
  const hm::Model model = hm::Model::from_urdf_file(HYQ_URDF);
  const auto& robot = simtest::robot();
  for (int f = 0; f < 4; ++f) {
    EXPECT_GT(model.foot_radius(static_cast<hm::Leg>(f)), 0.01);
    EXPECT_EQ(model.foot_radius(static_cast<hm::Leg>(f)), robot.feet[static_cast<std::size_t>(f)].radius);
  }
}
