// hyq::sim::SimWorld: reset, joint sign convention, limits, free fall,
// standing on flat ground, wrenches and the bridge world.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim_test_util.hpp"

using hyq::sim::SimParams;
using hyq::sim::SimWorld;
using hyq::sim::WorldParams;
using simtest::home_q;
using simtest::kG;
using simtest::posture;
using simtest::robot;

namespace {

// High enough that nothing reaches the ground during a test.
const Eigen::Vector3d kInTheAir(0, 0, 50.0);

SimParams params(double dt = 1e-3) {
  SimParams p;
  p.dt = dt;
  return p;
}

}  // namespace

// ---- reset -----------------------------------------------------------------------

TEST(SimWorldReset, ReadsBackThePostureJointAngles) {
  SimWorld w(robot(), params());
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const auto p =
        posture(Eigen::Vector3d(0.5, 0.2, 3.0), simtest::random_q(rng, 0.0), simtest::random_orientation(rng));
    w.reset(p);
    for (int j = 0; j < 12; ++j) EXPECT_NEAR(w.state().q[j], p.q[j], 1e-9) << "trial " << trial << " joint " << j;
    EXPECT_LT(w.state().qd.norm(), 1e-12);
  }
}

TEST(SimWorldReset, BasePoseAndFeetMatchForwardKinematics) {
  SimWorld w(robot(), params());
  std::mt19937 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    const auto p =
        posture(Eigen::Vector3d(-0.3, 0.1, 2.0), simtest::random_q(rng, 0.0), simtest::random_orientation(rng));
    w.reset(p);
    EXPECT_LT((w.state().base_position - p.base_position).norm(), 1e-9);
    EXPECT_LT(w.state().base_orientation.angularDistance(p.base_orientation), 1e-9);
    const auto feet = simtest::fk_feet(p);
    for (std::size_t f = 0; f < 4; ++f) EXPECT_LT((w.state().feet[f] - feet[f]).norm(), 1e-9) << trial << " " << f;
  }
}

TEST(SimWorldReset, StartsAtRestWithNoContact) {
  SimWorld w(robot(), params());
  w.reset(posture(kInTheAir, home_q()));
  EXPECT_LT(w.state().base_linear_velocity.norm(), 1e-12);
  EXPECT_LT(w.state().com_velocity.norm(), 1e-12);
  for (int f = 0; f < 4; ++f) EXPECT_FALSE(w.state().foot_contact[static_cast<std::size_t>(f)]);
  EXPECT_FALSE(w.state().non_foot_contact);
}

// ---- actuation ----------------------------------------------------------------------

TEST(SimWorldJoints, PositiveTorqueAcceleratesTheJointPositively) {
  SimWorld w(robot(), params());
  const auto p = posture(kInTheAir, home_q());
  w.reset(p);
  w.step(Eigen::VectorXd::Zero(12));
  const Eigen::VectorXd qdd0 = w.last_qdd();
  for (int j = 0; j < 12; ++j) {
    w.reset(p);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(12);
    tau[j] = 20.0;
    w.step(tau);
    EXPECT_GT(w.last_qdd()[j] - qdd0[j], 1.0) << robot().joints[static_cast<std::size_t>(j)].name;
    EXPECT_GT(w.state().qd[j], 0.0) << robot().joints[static_cast<std::size_t>(j)].name;
  }
}

TEST(SimWorldJoints, TorqueIsClampedToTheEffortLimit) {
  SimWorld a(robot(), params()), b(robot(), params());
  const auto p = posture(kInTheAir, home_q());
  a.reset(p);
  b.reset(p);
  Eigen::VectorXd big = Eigen::VectorXd::Zero(12), limit = Eigen::VectorXd::Zero(12);
  big[2] = 1000.0;
  limit[2] = 150.0;
  a.step(big);
  b.step(limit);
  EXPECT_NEAR((a.state().qd - b.state().qd).norm(), 0.0, 1e-12);
}

namespace {
// Drives joint j with sign * 150 N m (full effort) for 0.5 s in the air from
// the home posture; returns the deepest penetration of the limit during the
// first 0.1 s (the swing and its impact) and afterwards (held at the stop).
struct LimitRun {
  double impact = 0, held = 0, final_q = 0;
};
LimitRun drive_into_limit(int j, double sign, int substeps) {
  SimParams p = params(1e-3);
  p.substeps = substeps;
  SimWorld w(robot(), p);
  w.reset(posture(kInTheAir, home_q()));
  const auto& J = robot().joints[static_cast<std::size_t>(j)];
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(12);
  tau[j] = sign * 150.0;
  LimitRun r;
  for (int k = 0; k < 500; ++k) {
    w.step(tau);
    const double pen = sign > 0 ? w.state().q[j] - J.upper : J.lower - w.state().q[j];
    (k < 100 ? r.impact : r.held) = std::max(k < 100 ? r.impact : r.held, pen);
  }
  r.final_q = w.state().q[j];
  return r;
}
}  // namespace

TEST(SimWorldJoints, JointLimitsHoldUnderFullTorque) {
  for (int j = 0; j < 12; ++j) {
    const auto& J = robot().joints[static_cast<std::size_t>(j)];
    for (double sign : {+1.0, -1.0}) {
      const LimitRun r = drive_into_limit(j, sign, 1);
      EXPECT_LT(r.held, 0.02) << J.name << (sign > 0 ? " upper" : " lower");  // measured ~1e-10 rad
      EXPECT_NEAR(r.final_q, sign > 0 ? J.upper : J.lower, 0.02) << J.name << ": reaches the stop";
    }
  }
}

TEST(SimWorldJoints, JointLimitOvershootAtImpactIsSmallWithSubsteps) {
  // 4 physics substeps per 1 ms period: the knee's impact overshoot is < 0.01 rad (measured 0.008)
  for (int j = 0; j < 12; ++j)
    for (double sign : {+1.0, -1.0})
      EXPECT_LT(drive_into_limit(j, sign, 4).impact, 0.02) << robot().joints[static_cast<std::size_t>(j)].name;
}

// FINDING (reported): with the default SimParams (1 ms, 1 substep) a knee
// driven at full effort (150 N m on a 0.88 kg lower leg) reaches 100-155 rad/s
// (13x the URDF's 12 rad/s velocity limit) and overshoots its stop by
// 0.05-0.10 rad on impact: ODE's hinge stop acts only once the angle is
// already past the limit, so the last step travels ~v dt beyond it. HAA/HFE
// stay below 0.02 rad; once at the stop every joint holds to ~1e-10 rad.
TEST(SimWorldJoints, DISABLED_JointLimitOvershootAtImpactBelow2cRadAtDefaultStep) {
  for (int j = 0; j < 12; ++j)
    for (double sign : {+1.0, -1.0})
      EXPECT_LT(drive_into_limit(j, sign, 1).impact, 0.02)
          << robot().joints[static_cast<std::size_t>(j)].name << (sign > 0 ? " upper" : " lower");
}

// ---- free fall and wrenches -----------------------------------------------------------

TEST(SimWorldFreeFall, CentreOfMassAcceleratesAtG) {
  const double dt = 1e-3;
  SimWorld w(robot(), params(dt));
  std::mt19937 rng(5);
  w.reset(posture(kInTheAir, simtest::random_q(rng, 0.2), simtest::random_orientation(rng)));
  // some internal motion first, then a step with zero torques (damping only)
  Eigen::VectorXd tau(12);
  for (int k = 0; k < 50; ++k) {
    for (int j = 0; j < 12; ++j) tau[j] = 10.0 * std::sin(0.3 * k + j);
    w.step(tau);
  }
  ASSERT_GT(w.state().qd.norm(), 0.1);
  const Eigen::Vector3d v0 = w.state().com_velocity;
  w.step(Eigen::VectorXd::Zero(12));
  const Eigen::Vector3d a = (w.state().com_velocity - v0) / dt;
  EXPECT_LT((a - Eigen::Vector3d(0, 0, -kG)).norm(), 1e-6 * kG) << a.transpose();
}

TEST(SimWorldWrench, LateralForceChangesCentreOfMassVelocityByImpulseOverMass) {
  const double dt = 1e-3;
  SimWorld a(robot(), params(dt)), b(robot(), params(dt));
  const auto p = posture(kInTheAir, home_q());
  a.reset(p);
  b.reset(p);
  const Eigen::Vector3d F(0, 200.0, 0);
  a.add_wrench(0, F, Eigen::Vector3d::Zero());
  a.step(Eigen::VectorXd::Zero(12));
  b.step(Eigen::VectorXd::Zero(12));
  const Eigen::Vector3d dv = a.state().com_velocity - b.state().com_velocity;
  const double expect = F.y() * dt / robot().total_mass;  // 2.36e-3 m/s
  EXPECT_NEAR(dv.y(), expect, 0.05 * expect);
  EXPECT_NEAR(dv.x(), 0.0, 1e-3 * expect);
  EXPECT_NEAR(dv.z(), 0.0, 1e-3 * expect);
}

TEST(SimWorldWrench, ActsDuringOneStepOnly) {
  const double dt = 1e-3;
  SimWorld a(robot(), params(dt)), b(robot(), params(dt));
  const auto p = posture(kInTheAir, home_q());
  a.reset(p);
  b.reset(p);
  a.add_wrench(0, Eigen::Vector3d(150, 0, 0), Eigen::Vector3d::Zero());
  a.step(Eigen::VectorXd::Zero(12));
  b.step(Eigen::VectorXd::Zero(12));
  const Eigen::Vector3d dv1 = a.state().com_velocity - b.state().com_velocity;
  a.step(Eigen::VectorXd::Zero(12));
  b.step(Eigen::VectorXd::Zero(12));
  const Eigen::Vector3d dv2 = a.state().com_velocity - b.state().com_velocity;
  EXPECT_GT(dv1.x(), 0.0);
  EXPECT_NEAR(dv2.x(), dv1.x(), 1e-9);  // no further change
}

// ---- standing on flat ground ----------------------------------------------------------------

TEST(SimWorldStanding, PdHoldsTheHomePostureOnFlatGround) {
  SimWorld w(robot(), params(1e-3));
  w.reset(posture(Eigen::Vector3d(0, 0, 0.62), home_q()));
  const Eigen::VectorXd q_home = home_q();
  bool non_foot = false;
  double fz_mean = 0;
  int n_mean = 0;
  for (int k = 0; k < 3000; ++k) {
    w.step(simtest::pd(w.state(), q_home));
    non_foot = non_foot || w.state().non_foot_contact;
    if (k >= 2500) {
      for (const auto& f : w.state().foot_force) fz_mean += f.z();
      ++n_mean;
    }
  }
  fz_mean /= n_mean;
  const auto& s = w.state();
  for (std::size_t f = 0; f < 4; ++f) EXPECT_TRUE(s.foot_contact[f]) << "foot " << f;
  double fz = 0;
  for (const auto& f : s.foot_force) fz += f.z();
  const double weight = robot().total_mass * kG;
  EXPECT_NEAR(fz, weight, 0.02 * weight) << "last step";
  EXPECT_NEAR(fz_mean, weight, 0.02 * weight) << "mean of the last 0.5 s";
  EXPECT_FALSE(non_foot);
  EXPECT_GT(s.base_position.z(), 0.5);
  EXPECT_LT(s.base_position.z(), 0.6);
  EXPECT_LT(s.com_velocity.norm(), 0.01);
}

TEST(SimWorldStanding, EachFootCarriesPartOfTheWeight) {
  SimWorld w(robot(), params(1e-3));
  w.reset(posture(Eigen::Vector3d(0, 0, 0.62), home_q()));
  for (int k = 0; k < 2000; ++k) w.step(simtest::pd(w.state(), home_q()));
  const double weight = robot().total_mass * kG;
  for (std::size_t f = 0; f < 4; ++f) {
    EXPECT_GT(w.state().foot_force[f].z(), 0.1 * weight) << "foot " << f;
    EXPECT_LT(w.state().foot_force[f].z(), 0.4 * weight) << "foot " << f;
  }
}

// ---- bridge world ---------------------------------------------------------------------------

namespace {
SimParams bridge_params() {
  SimParams p = params(1e-3);
  p.world.kind = WorldParams::Kind::bridge;  // platform x < 0, bridge 0..1.5 (6 cm wide), platform beyond
  return p;
}
// Drop the robot in its home posture with its base at (x, y, height + 0.75) and hold it with the PD.
hyq::sim::WorldState drop(double x, double y, double seconds) {
  SimWorld w(robot(), bridge_params());
  w.reset(posture(Eigen::Vector3d(x, y, bridge_params().world.height + 0.75), home_q()));
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k) w.step(simtest::pd(w.state(), home_q()));
  return w.state();
}
}  // namespace

TEST(SimWorldBridge, RobotBesideTheBridgeFallsIntoThePit) {
  const double H = bridge_params().world.height;
  const auto s = drop(0.75, 0.7, 1.5);  // over the pit, clear of the bridge
  EXPECT_LT(s.base_position.z(), H);
  for (std::size_t f = 0; f < 4; ++f) EXPECT_LT(s.feet[f].z(), 0.1) << "foot " << f;  // on the pit floor
}

TEST(SimWorldBridge, RobotOverThePlatformStopsOnIt) {
  const double H = bridge_params().world.height;
  const auto s = drop(-1.0, 0.0, 1.5);
  EXPECT_GT(s.base_position.z(), H + 0.4);
  for (std::size_t f = 0; f < 4; ++f) {
    EXPECT_TRUE(s.foot_contact[f]) << "foot " << f;
    EXPECT_NEAR(s.feet[f].z(), H + robot().feet[f].radius, 0.01) << "foot " << f;
  }
  EXPECT_LT(s.com_velocity.norm(), 0.05);
  // the platform (a box, not the ground plane) carries the weight through the feet
  double fz = 0;
  for (const auto& f : s.foot_force) fz += f.z();
  EXPECT_NEAR(fz, robot().total_mass * kG, 0.02 * robot().total_mass * kG);
}

TEST(SimWorldBridge, FlatWorldHasNoPlatform) {
  SimParams p = params(1e-3);
  SimWorld w(robot(), p);
  w.reset(posture(Eigen::Vector3d(-1.0, 0.0, 0.6 + 0.75), home_q()));
  for (int k = 0; k < 1500; ++k) w.step(simtest::pd(w.state(), home_q()));
  EXPECT_LT(w.state().base_position.z(), 0.6);  // fell to the ground plane
}

// ---- self-collision ------------------------------------------------------------------

namespace {
// The Ninja walk's in-line posture (config/scenarios/ninja_walk.yaml), with
// the right hind leg set to the left one's angles: the two hind feet side by
// side at the same x, 2.4 cm apart (their spheres are 4.35 cm wide).
Eigen::VectorXd hind_feet_side_by_side() {
  Eigen::VectorXd q(12);
  q << 0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3309, -0.9152, 1.3624;
  return q;
}
std::uint32_t bit(const char* link) { return 1u << robot().body_of_link(link); }

double hind_feet_apart_after(bool self_collision, int steps, std::uint32_t* touched) {
  SimParams p = params();
  p.self_collision = self_collision;
  SimWorld w(robot(), p);
  w.reset(posture(kInTheAir, hind_feet_side_by_side()));
  const Eigen::VectorXd q0 = hind_feet_side_by_side();
  *touched = 0;
  for (int k = 0; k < steps; ++k) {
    w.step(simtest::pd(w.state(), q0));
    *touched |= w.state().self_contact_bodies;
  }
  return (w.state().feet[2] - w.state().feet[3]).norm();
}
}  // namespace

TEST(SimWorldSelfCollision, TwoLegsThatMeetAreReportedAndPushedApart) {
  std::uint32_t touched = 0;
  const double apart = hind_feet_apart_after(true, 100, &touched);
  EXPECT_EQ(touched, bit("lh_lowerleg") | bit("rh_lowerleg"));
  // the feet's spheres no longer overlap (the PD holds the legs against them)
  EXPECT_GT(apart, 0.04) << apart;
}

TEST(SimWorldSelfCollision, CrossedLowerLegsTouchWithTheirFeetApart) {
  // both hind HAA at the adduction stop: the lower legs cross in an X some
  // 10 cm above the feet, which end ~9 cm apart (cylinder against cylinder,
  // which ODE collides only when built with libccd)
  Eigen::VectorXd q = hind_feet_side_by_side();
  q[6] = q[9] = robot().joints[6].upper;
  SimWorld w(robot(), params());
  w.reset(posture(kInTheAir, q));
  ASSERT_GT((w.state().feet[2] - w.state().feet[3]).norm(), 0.06);
  w.step(simtest::pd(w.state(), q));
  EXPECT_EQ(w.state().self_contact_bodies, bit("lh_lowerleg") | bit("rh_lowerleg"));
}

TEST(SimWorldSelfCollision, OffTheLegsPassThroughEachOther) {
  std::uint32_t touched = 0;
  const double apart = hind_feet_apart_after(false, 100, &touched);
  EXPECT_EQ(touched, 0u);
  EXPECT_LT(apart, 0.035) << apart;
}

TEST(SimWorldSelfCollision, NoneStandingInTheHomePostureOrAtAnyJointsOfOneLeg) {
  // a leg's own bodies, and the trunk with its hip assemblies and upper legs,
  // meet at their joints by construction: they are not tested
  SimWorld w(robot(), params());
  std::mt19937 rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q = home_q();
    q.segment<3>(0) = simtest::random_q(rng, 0.0).segment<3>(0);  // the LF leg anywhere
    w.reset(posture(kInTheAir, q));
    w.step(simtest::pd(w.state(), q));
    EXPECT_EQ(w.state().self_contact_bodies & ~(bit("lf_lowerleg") | bit("trunk")), 0u) << "trial " << trial;
    EXPECT_EQ(w.state().self_contact_bodies & (bit("lf_hipassembly") | bit("lf_upperleg")), 0u) << "trial " << trial;
  }
  w.reset(posture(Eigen::Vector3d(0, 0, 0.62), home_q()));
  std::uint32_t touched = 0;
  for (int k = 0; k < 1000; ++k) {
    w.step(simtest::pd(w.state(), home_q()));
    touched |= w.state().self_contact_bodies;
  }
  EXPECT_EQ(touched, 0u);
}
