// hyq::sim::SimBackend: the watchdog, the command delay, pushes, and the
// sensors' reading with gravity from the world's parameters.
#include "hyq/sim/sim_backend.hpp"

#include <gtest/gtest.h>

#include "sim_test_util.hpp"

namespace {

using hyq::sim::BackendParams;
using hyq::sim::NoiseSource;
using hyq::sim::SimBackend;

constexpr std::uint64_t kMs = 1'000'000;

BackendParams params() {
  BackendParams p;
  p.sim.dt = 0.001;
  p.watchdog_ns = 10 * kMs;
  return p;
}

// Standing in the home posture: the feet 2 cm above the ground.
hyq::sim::Posture standing() { return simtest::posture(Eigen::Vector3d(0, 0, 0.62), simtest::home_q()); }

TEST(SimBackend, DampingUntilTheFirstCommandThenTorqueUntilCommandsStop) {
  SimBackend b(simtest::robot(), params(), NoiseSource(1));
  b.reset(standing());
  EXPECT_TRUE(b.damping());
  EXPECT_EQ(b.step(), SimBackend::Watchdog::unchanged);  // nothing ever came
  b.command(b.time_ns(), Eigen::VectorXd::Zero(12));
  EXPECT_EQ(b.step(), SimBackend::Watchdog::resumed);
  EXPECT_FALSE(b.damping());
  // The last command drives 10 ms of robot time; then damping.
  int steps_to_trip = 1;
  while (b.step() != SimBackend::Watchdog::tripped) {
    ++steps_to_trip;
    ASSERT_LT(steps_to_trip, 100);
  }
  EXPECT_EQ(steps_to_trip, 10);
  EXPECT_TRUE(b.damping());
  EXPECT_EQ(b.watchdog_trips(), 1u);
}

TEST(SimBackend, ACommandDrivesTheStepsFromItsStampPlusTheDelay) {
  BackendParams p = params();
  p.command_delay_steps = 3;
  SimBackend b(simtest::robot(), p, NoiseSource(1));
  b.reset(standing());
  b.command(0, Eigen::VectorXd::Zero(12));
  EXPECT_EQ(b.step(), SimBackend::Watchdog::unchanged);  // t = 0: not due before 3 ms
  EXPECT_EQ(b.step(), SimBackend::Watchdog::unchanged);
  EXPECT_EQ(b.step(), SimBackend::Watchdog::unchanged);
  EXPECT_EQ(b.step(), SimBackend::Watchdog::resumed);  // t = 3 ms
  EXPECT_EQ(b.time_ns(), 4 * kMs);
}

TEST(SimBackend, APushActsOnlyInItsWindowAndAnUnknownLinkIsRefused) {
  SimBackend b(simtest::robot(), params(), NoiseSource(1));
  hyq::sim::Posture floating = standing();
  floating.base_position.z() = 5.0;  // in the air: the push alone moves it sideways
  b.reset(floating);
  EXPECT_FALSE(b.push("no_such_link", Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), 0, kMs));
  EXPECT_FALSE(b.push("trunk", Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d::Zero(), 0, kMs));
  ASSERT_TRUE(b.push("trunk", Eigen::Vector3d(0, 500, 0), Eigen::Vector3d::Zero(), 5 * kMs, 10 * kMs));
  for (int i = 0; i < 5; ++i) b.step();
  EXPECT_NEAR(b.truth().base_linear_velocity.y(), 0.0, 1e-9);  // not yet
  for (int i = 0; i < 10; ++i) b.step();
  const double vy = b.truth().base_linear_velocity.y();
  EXPECT_GT(vy, 0.05);  // 500 N for 10 ms on ~85 kg: ~0.06 m/s
  for (int i = 0; i < 10; ++i) b.step();
  EXPECT_TRUE(b.pushes().empty());  // expired
  EXPECT_NEAR(b.truth().base_linear_velocity.y(), vy, 0.01);
}

TEST(SimBackend, TheImuTakesItsGravityFromTheWorld) {
  BackendParams p = params();
  p.sim.gravity = Eigen::Vector3d(0, 0, -3.7);  // Mars
  SimBackend b(simtest::robot(), p, NoiseSource(1));
  hyq::sim::Posture floating = standing();
  floating.base_position.z() = 50.0;
  b.reset(floating);
  b.step();
  // In free fall the specific force is zero only if the IMU subtracts the
  // gravity the world applies (with Earth's, it would read 6.1 m/s^2).
  EXPECT_NEAR(b.measure().imu.linear_acceleration.norm(), 0.0, 0.05);
}

TEST(SimBackend, ASeedIsARobot) {
  BackendParams p = params();
  p.encoders.q_std = 1e-3;
  p.torque_sensors.offset_std = 0.5;
  p.imu.gyro_std = 0.01;
  auto reading = [&](std::uint64_t seed) {
    SimBackend b(simtest::robot(), p, NoiseSource(seed));
    b.reset(standing());
    b.step();
    return b.measure();
  };
  const auto a = reading(7), again = reading(7), other = reading(8);
  EXPECT_EQ(a.q, again.q);
  EXPECT_EQ(a.tau, again.tau);
  EXPECT_EQ(a.imu.angular_velocity, again.imu.angular_velocity);
  EXPECT_NE(a.q, other.q);
}

}  // namespace
