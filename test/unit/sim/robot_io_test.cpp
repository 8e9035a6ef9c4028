// hyq::sim robot_io: the simulated IMU, encoders, torque sensing, actuators,
// command delay and model error, each against what it must model.
#include "hyq/sim/robot_io.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "hyq/sim/robot_description.hpp"
#include "sim_test_util.hpp"

using namespace hyq::sim;

namespace {

const Eigen::Vector3d kGravity(0, 0, -9.81);
constexpr double kDt = 1e-3;

BaseMotion tilted_motion() {
  BaseMotion m;
  m.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  m.angular_velocity = Eigen::Vector3d(0.2, -0.5, 1.0);
  m.linear_acceleration = Eigen::Vector3d(0.5, -0.2, 1.5);
  return m;
}

double sample_std(const std::vector<double>& v) {
  double mean = 0, sq = 0;
  for (double x : v) mean += x;
  mean /= v.size();
  for (double x : v) sq += (x - mean) * (x - mean);
  return std::sqrt(sq / (v.size() - 1));
}

}  // namespace

// ---- IMU -------------------------------------------------------------------------

TEST(ImuModel, IdealAtTheBaseGivesTheTruthInTheBaseFrame) {
  NoiseSource noise(1);
  ImuModel imu(ImuParams{}, kGravity);
  const BaseMotion m = tilted_motion();
  const ImuReading r = imu.measure(m, kDt, noise);
  const Eigen::Matrix3d R = m.orientation.toRotationMatrix();
  EXPECT_LT((r.angular_velocity - R.transpose() * m.angular_velocity).norm(), 1e-12);
  EXPECT_LT((r.linear_acceleration - R.transpose() * (m.linear_acceleration - kGravity)).norm(), 1e-12);
  EXPECT_LT(r.orientation.angularDistance(m.orientation), 1e-12);
}

TEST(ImuModel, AtRestTheAccelerometerReadsTheGravityReactionUp) {
  NoiseSource noise(1);
  ImuModel imu(ImuParams{}, kGravity);
  const ImuReading r = imu.measure(BaseMotion{}, kDt, noise);
  EXPECT_LT((r.linear_acceleration - Eigen::Vector3d(0, 0, 9.81)).norm(), 1e-12);
}

TEST(ImuModel, AMountedUnitReadsInItsOwnFrameWithTheLeverArm) {
  ImuParams p;
  p.mount.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.mount.translation() = Eigen::Vector3d(0.2, 0.0, 0.0);
  ImuModel imu(p, kGravity);
  NoiseSource noise(1);
  // The trunk turning about z at 2 rad/s, its origin still: the unit 0.2 m
  // out on x feels the centripetal 0.8 m/s^2 towards the origin.
  BaseMotion m;
  m.angular_velocity = Eigen::Vector3d(0, 0, 2.0);
  const ImuReading r = imu.measure(m, kDt, noise);
  const Eigen::Matrix3d R_bi = p.mount.linear();
  EXPECT_LT((r.angular_velocity - Eigen::Vector3d(0, 0, 2.0)).norm(), 1e-12);  // z is z in both frames
  const Eigen::Vector3d expected_base(-0.8, 0.0, 9.81);
  EXPECT_LT((r.linear_acceleration - R_bi.transpose() * expected_base).norm(), 1e-12);
  EXPECT_LT(r.orientation.angularDistance(Eigen::Quaterniond(R_bi)), 1e-12);
  // and an angular acceleration adds alpha x r
  m.angular_velocity.setZero();
  m.angular_acceleration = Eigen::Vector3d(0, 0, 5.0);
  const ImuReading r2 = imu.measure(m, kDt, noise);
  EXPECT_LT((r2.linear_acceleration - R_bi.transpose() * Eigen::Vector3d(0, 1.0, 9.81)).norm(), 1e-12);
}

TEST(ImuModel, BiasRandomWalkGrowsWithTheSquareRootOfTime) {
  ImuParams p;
  p.gyro_bias_walk = 0.01;   // rad/s/sqrt(s)
  p.accel_bias_walk = 0.02;  // m/s^2/sqrt(s)
  std::vector<double> gyro, accel;
  for (int seed = 1; seed <= 200; ++seed) {
    NoiseSource noise(seed);
    ImuModel imu(p, kGravity);
    for (int k = 0; k < 4000; ++k) imu.measure(BaseMotion{}, kDt, noise);  // 4 s
    gyro.push_back(imu.gyro_bias().x());
    accel.push_back(imu.accel_bias().y());
  }
  EXPECT_NEAR(sample_std(gyro), 0.01 * 2.0, 0.004);
  EXPECT_NEAR(sample_std(accel), 0.02 * 2.0, 0.008);
}

TEST(ImuModel, TheUnitsOrientationDriftsInYawAndStaysBoundedInTilt) {
  ImuParams p;
  p.tilt_drift_std = 0.01;
  p.tilt_drift_time_s = 0.5;
  p.yaw_drift_rate = 0.002;  // rad/s
  std::vector<double> roll;
  NoiseSource noise(3);
  ImuModel imu(p, kGravity);
  for (int k = 0; k < 60000; ++k) {
    const ImuReading r = imu.measure(BaseMotion{}, kDt, noise);
    if (k % 500 == 0 && k > 5000) roll.push_back(imu.orientation_drift().x());
    if (k == 59999) {
      // 60 s at 2 mrad/s: 0.12 rad of heading, and the reading shows it
      EXPECT_NEAR(imu.orientation_drift().z(), 0.12, 1e-9);
      const Eigen::Vector3d heading = r.orientation * Eigen::Vector3d::UnitX();
      EXPECT_NEAR(std::atan2(heading.y(), heading.x()), 0.12, 0.05);
    }
  }
  EXPECT_NEAR(sample_std(roll), 0.01, 0.003);
}

TEST(ImuModel, TheSameSeedGivesTheSameSamples) {
  ImuParams p;
  p.gyro_std = 0.01;
  p.accel_std = 0.1;
  p.gyro_bias_walk = 0.001;
  p.orientation_std = 0.002;
  NoiseSource a(7), b(7), c(8);
  ImuModel ia(p, kGravity), ib(p, kGravity), ic(p, kGravity);
  const BaseMotion m = tilted_motion();
  for (int k = 0; k < 10; ++k) {
    const ImuReading ra = ia.measure(m, kDt, a), rb = ib.measure(m, kDt, b), rc = ic.measure(m, kDt, c);
    EXPECT_EQ(ra.angular_velocity, rb.angular_velocity);
    EXPECT_EQ(ra.linear_acceleration, rb.linear_acceleration);
    EXPECT_NE(ra.angular_velocity, rc.angular_velocity);
  }
}

// ---- encoders --------------------------------------------------------------------

TEST(EncoderModel, QuantisesToWholeCounts) {
  EncoderParams p;
  p.counts_per_rev = 1000;
  EncoderModel enc(p, 12);
  NoiseSource noise(1);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(12, -1.3, 2.1), qd = Eigen::VectorXd::Zero(12), qm(12), qdm(12);
  enc.measure(q, qd, kDt, noise, qm, qdm);
  const double step = 2 * M_PI / 1000;
  for (int i = 0; i < 12; ++i) {
    EXPECT_LE(std::abs(qm[i] - q[i]), step / 2 + 1e-12);
    EXPECT_NEAR(std::remainder(qm[i], step), 0.0, 1e-9);
  }
}

TEST(EncoderModel, DifferentiatedRateFollowsARampAndHasTheQuantisationNoiseOfTheDifference) {
  EncoderParams p;
  p.counts_per_rev = 80000;
  p.differentiate = true;
  EncoderModel enc(p, 12);
  NoiseSource noise(1);
  Eigen::VectorXd q(12), qd = Eigen::VectorXd::Constant(12, 0.7), qm(12), qdm(12);
  double sum = 0;
  int n = 0;
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    q.setConstant(0.1 + 0.7 * k * kDt);
    enc.measure(q, qd, kDt, noise, qm, qdm);
    if (k < 10) continue;
    sum += qdm[3];
    ++n;
    worst = std::max(worst, std::abs(qdm[3] - 0.7));
  }
  EXPECT_NEAR(sum / n, 0.7, 1e-3);
  // an unfiltered difference is off by at most one count per period
  EXPECT_LE(worst, 2 * M_PI / 80000 / kDt + 1e-9);
  EXPECT_GT(worst, 0.01);  // and it is off: the driver's rate is not the truth
}

TEST(EncoderModel, TheFilteredRateLagsAndSmooths) {
  EncoderParams p;
  p.counts_per_rev = 80000;
  p.differentiate = true;
  p.velocity_filter_hz = 50;
  EncoderModel enc(p, 12);
  NoiseSource noise(1);
  Eigen::VectorXd q(12), qd = Eigen::VectorXd::Zero(12), qm(12), qdm(12);
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    q.setConstant(0.7 * k * kDt);
    enc.measure(q, qd, kDt, noise, qm, qdm);
    if (k == 3) {
      EXPECT_LT(qdm[0], 0.5);  // still rising
    }
    if (k > 200) worst = std::max(worst, std::abs(qdm[0] - 0.7));
  }
  EXPECT_LT(worst, 0.03);
}

TEST(EncoderModel, WithoutDifferentiationTheRateIsTheTruthPlusItsNoise) {
  EncoderParams p;
  p.qd_std = 0.05;
  EncoderModel enc(p, 12);
  NoiseSource noise(2);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(12), qd = Eigen::VectorXd::Constant(12, 1.0), qm(12), qdm(12);
  std::vector<double> v;
  for (int k = 0; k < 2000; ++k) {
    enc.measure(q, qd, kDt, noise, qm, qdm);
    v.push_back(qdm[5]);
  }
  EXPECT_NEAR(sample_std(v), 0.05, 0.005);
  EXPECT_EQ(qm, q);
}

// ---- torque sensing -------------------------------------------------------------

TEST(TorqueSensorModel, EachJointHasItsOwnOffsetAndGain) {
  TorqueSensorParams p;
  p.offset_std = 2.0;
  p.scale_error_std = 0.05;
  NoiseSource noise(4);
  TorqueSensorModel sensor(p, 12, noise);
  EXPECT_NE(sensor.offsets()[0], sensor.offsets()[1]);
  Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(12, -100, 100), measured(12);
  sensor.measure(tau, noise, measured);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(measured[i], sensor.gains()[i] * tau[i] + sensor.offsets()[i], 1e-12);
  EXPECT_GT((measured - tau).cwiseAbs().maxCoeff(), 0.5);  // the measured torque is no longer the command
}

TEST(TorqueSensorModel, IdealMeasuresTheAppliedTorque) {
  NoiseSource noise(4);
  TorqueSensorModel sensor(TorqueSensorParams{}, 12, noise);
  Eigen::VectorXd tau = Eigen::VectorXd::LinSpaced(12, -100, 100), measured(12);
  sensor.measure(tau, noise, measured);
  EXPECT_EQ(measured, tau);
}

// ---- actuators ----------------------------------------------------------------------

TEST(ActuatorModel, IdealAppliesTheCommandClampedToTheEffortLimit) {
  ActuatorModel act(ActuatorParams{}, Eigen::VectorXd::Constant(12, 150), Eigen::VectorXd::Constant(12, 12));
  Eigen::VectorXd cmd = Eigen::VectorXd::LinSpaced(12, -200, 200), qd = Eigen::VectorXd::Zero(12), out(12);
  act.apply(cmd, qd, kDt, out);
  for (int i = 0; i < 12; ++i) EXPECT_DOUBLE_EQ(out[i], std::clamp(cmd[i], -150.0, 150.0));
}

TEST(ActuatorModel, AFirstOrderLagReaches63PercentAfterOneTimeConstant) {
  ActuatorParams p;
  p.bandwidth_hz = 1.0 / (2 * M_PI * 0.008);  // a time constant of 8 ms
  ActuatorModel act(p, Eigen::VectorXd::Constant(12, 150), Eigen::VectorXd::Constant(12, 12));
  Eigen::VectorXd cmd = Eigen::VectorXd::Constant(12, 100), qd = Eigen::VectorXd::Zero(12), out(12);
  for (int k = 0; k < 8; ++k) act.apply(cmd, qd, kDt, out);
  EXPECT_NEAR(out[0], 100 * (1 - std::exp(-1.0)), 1e-9);
  act.reset();
  act.apply(cmd, qd, kDt, out);
  EXPECT_LT(out[0], 20);
}

TEST(ActuatorModel, TheFlowLimitTakesPushingTorqueAwayWithSpeedButNotBraking) {
  ActuatorParams p;
  p.limit_velocity = true;
  ActuatorModel act(p, Eigen::VectorXd::Constant(12, 150), Eigen::VectorXd::Constant(12, 12));
  Eigen::VectorXd cmd = Eigen::VectorXd::Constant(12, 150), qd = Eigen::VectorXd::Constant(12, 6), out(12);
  act.apply(cmd, qd, kDt, out);
  EXPECT_NEAR(out[0], 150 * 0.75, 1e-9);  // half the speed: three quarters of the pressure
  cmd.setConstant(-150);
  act.apply(cmd, qd, kDt, out);
  EXPECT_DOUBLE_EQ(out[0], -150);  // braking
  qd.setConstant(13);
  cmd.setConstant(50);
  act.apply(cmd, qd, kDt, out);
  EXPECT_DOUBLE_EQ(out[0], 0);  // past the limit it cannot push further
}

// ---- command delay -------------------------------------------------------------------

TEST(CommandDelayLine, TheCommandAnsweringStateKDrivesTheStepsFromKPlusDelay) {
  for (int d = 0; d <= CommandDelayLine::kMaxDelaySteps; ++d) {
    CommandDelayLine line(d, 1000000, 12);
    for (std::uint64_t k = 0; k < 40; ++k) {
      line.push(k * 1000000, Eigen::VectorXd::Constant(12, static_cast<double>(k)));
      const auto* e = line.due(k * 1000000);
      if (k < static_cast<std::uint64_t>(d)) {
        EXPECT_EQ(e, nullptr) << d << " " << k;
      } else {
        ASSERT_NE(e, nullptr) << d << " " << k;
        EXPECT_EQ(e->stamp_ns, (k - d) * 1000000) << d;
        EXPECT_EQ(e->tau[0], static_cast<double>(k - d));
      }
    }
  }
}

TEST(CommandDelayLine, RefusesAnOlderCommandAndAnOutOfRangeDelay) {
  CommandDelayLine line(2, 1000, 12);
  EXPECT_TRUE(line.push(5000, Eigen::VectorXd::Zero(12)));
  EXPECT_FALSE(line.push(4000, Eigen::VectorXd::Ones(12)));
  EXPECT_EQ(line.due(7000)->stamp_ns, 5000u);
  line.clear();
  EXPECT_EQ(line.due(100000), nullptr);
  EXPECT_THROW(CommandDelayLine(11, 1000, 12), std::invalid_argument);
  EXPECT_THROW(CommandDelayLine(-1, 1000, 12), std::invalid_argument);
}

// ---- model error -------------------------------------------------------------------

TEST(ModelError, APayloadAddsItsMassAtItsPlaceOnTheTrunk) {
  RobotDescription robot = simtest::robot();
  const double m0 = robot.total_mass, base_m0 = robot.bodies[0].mass;
  const Eigen::Vector3d base_com0 = robot.bodies[0].com;
  ModelErrorParams p;
  p.payload_mass = 5.0;
  p.payload_position = Eigen::Vector3d(0.03, 0.0, 0.1);
  NoiseSource noise(1);
  apply_model_error(p, noise, robot);
  EXPECT_NEAR(robot.total_mass, m0 + 5.0, 1e-12);
  EXPECT_NEAR(robot.bodies[0].mass, base_m0 + 5.0, 1e-12);
  const Eigen::Vector3d expected = (base_m0 * base_com0 + 5.0 * p.payload_position) / (base_m0 + 5.0);
  EXPECT_LT((robot.bodies[0].com - expected).norm(), 1e-12);
  // the inertia stays symmetric positive definite
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(robot.bodies[0].inertia);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

TEST(ModelError, LinkMassErrorsAreBoundedAndSeeded) {
  const RobotDescription& nominal = simtest::robot();
  ModelErrorParams p;
  p.link_mass_error = 0.1;
  RobotDescription a = nominal, b = nominal, c = nominal;
  NoiseSource na(5), nb(5), nc(6);
  apply_model_error(p, na, a);
  apply_model_error(p, nb, b);
  apply_model_error(p, nc, c);
  bool any_differs = false;
  for (std::size_t i = 0; i < nominal.bodies.size(); ++i) {
    const double r = a.bodies[i].mass / nominal.bodies[i].mass;
    EXPECT_GE(r, 0.9 - 1e-12);
    EXPECT_LE(r, 1.1 + 1e-12);
    EXPECT_EQ(a.bodies[i].mass, b.bodies[i].mass);
    any_differs |= a.bodies[i].mass != c.bodies[i].mass;
  }
  EXPECT_TRUE(any_differs);
  p.link_mass_error = 1.5;
  EXPECT_THROW(apply_model_error(p, na, a), std::invalid_argument);
}
