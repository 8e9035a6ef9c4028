// Rolling of HyQ's spherical feet (EstimatorParams::foot_rolling_compensation):
// the synthetic robot's rolling kinematics, the filter's known foot motion
// input, and the base position error while the trunk shifts with and without
// the compensation.
#include "estimator_test_util.hpp"

namespace {

using namespace esttest;

/// The trunk shifts smoothly by 2 * amplitude (x, y) and back, period 1 / frequency,
/// without turning (the shanks turn by ~0.2 rad for a 10 cm shift).
synth::Config shift_config(const Eigen::Vector3d& amplitude, bool noise, bool rolling = true) {
  synth::Config c;
  if (noise) c.noise = synth::Noise::realistic();
  c.start_delay_s = 0.5;
  c.position_amplitude = amplitude;
  c.position_frequency = Eigen::Vector3d(0.2, 0.2, 0.2);
  c.rpy_amplitude.setZero();
  c.foot_rolling = rolling;
  return c;
}

std::vector<synth::Sample> generate(const synth::Config& c, double duration_s) {
  synth::SyntheticRobot robot(hyq_model(), c);
  return robot.generate(static_cast<int>(std::lround(duration_s / c.dt)));
}

struct ShiftErrors {
  double position_xy_max = 0.0, position_max = 0.0, velocity_rms = 0.0, feet_max = 0.0, rolled_max = 0.0;
  std::vector<Eigen::Vector3d> position_error;  ///< per sample, world
};

/// Max xy norm of the difference of two runs' position errors, sample by sample.
double max_xy_difference(const ShiftErrors& a, const ShiftErrors& b) {
  EXPECT_EQ(a.position_error.size(), b.position_error.size());
  double m = 0.0;
  for (size_t k = 0; k < std::min(a.position_error.size(), b.position_error.size()); ++k)
    m = std::max(m, (a.position_error[k] - b.position_error[k]).head<2>().norm());
  return m;
}

ShiftErrors run_shift(const std::vector<synth::Sample>& samples, bool compensation) {
  he::EstimatorParams p;
  p.foot_rolling_compensation = compensation;
  he::Estimator est(hyq_model(), p);
  ShiftErrors e;
  e.position_error.reserve(samples.size());
  double sv = 0.0;
  int n = 0;
  const RunStats s = run(est, samples, 0.0, [&](const he::EstimatorOutput& o, const synth::Truth& t) {
    const Eigen::Vector3d d = o.position - t.position;
    e.position_error.push_back(d);
    e.position_xy_max = std::max(e.position_xy_max, d.head<2>().norm());
    e.position_max = std::max(e.position_max, d.norm());
    sv += (o.linear_velocity - t.linear_velocity).squaredNorm();
    ++n;
    for (int i = 0; i < hm::kNumLegs; ++i) {
      e.feet_max = std::max(e.feet_max, (o.feet_position_world[i] - t.feet_world[i]).norm());
      e.rolled_max = std::max(e.rolled_max, t.rolled[i].norm());
    }
  });
  EXPECT_EQ(s.rejected, 0);
  e.velocity_rms = std::sqrt(sv / std::max(n, 1));
  return e;
}

std::ostream& operator<<(std::ostream& os, const ShiftErrors& e) {
  return os << "position error max " << e.position_max * 1e3 << " mm (xy " << e.position_xy_max * 1e3
            << " mm), velocity rms " << e.velocity_rms << " m/s, feet max " << e.feet_max * 1e3 << " mm, rolled up to "
            << e.rolled_max * 1e3 << " mm";
}

// ------------------------------------------------------- synthetic robot

// The generated motion is rolling without slipping: the foot centre velocity
// from the model's kinematics (J v) plus omega_shank x (-r e_z) (the material
// point at the contact, omega_shank from the FK body velocities) is zero on
// every stance foot, and the centres stay at height r.
TEST(FootRolling, SyntheticStanceFeetRollWithoutSlipping) {
  const hm::Model& model = hyq_model();
  synth::Config c = shift_config(Eigen::Vector3d(0.05, 0.03, 0.0), false);
  c.rpy_amplitude = Eigen::Vector3d(0.03, 0.025, 0.04);  // turning too
  synth::SyntheticRobot robot(model, c);
  hm::Data data(model);
  double max_slip = 0.0, max_roll_speed = 0.0, max_rolled = 0.0, max_height_error = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const synth::Sample s = robot.sample(k);
    const synth::Truth& t = s.truth;
    // Noise-free sample: the inputs are the exact joint state.
    const Eigen::Matrix3d R = t.orientation.toRotationMatrix();
    const hm::ConfigVector q = hm::make_configuration(t.position, t.orientation, s.input.q);
    hm::TangentVector v;
    v << R.transpose() * t.linear_velocity, t.angular_velocity, s.input.qd;
    hm::forward_kinematics(model, data, q, v);
    hm::foot_jacobians_from_kinematics(model, data, true);
    for (int i = 0; i < hm::kNumLegs; ++i) {
      EXPECT_LT((data.foot_pos_world[i] - t.feet_world[i]).norm(), 1e-9);
      if (!t.stance[i]) continue;
      const int b = model.foot_body(static_cast<hm::Leg>(i));
      const Eigen::Vector3d omega_shank = data.oMi[static_cast<size_t>(b)].R * data.v[static_cast<size_t>(b)].ang;
      const Eigen::Vector3d centre_vel = data.foot_vel_world[i];
      const Eigen::Vector3d contact_vel = centre_vel + omega_shank.cross(Eigen::Vector3d(0, 0, -c.foot_radius));
      max_slip = std::max(max_slip, contact_vel.norm());
      max_roll_speed = std::max(max_roll_speed, centre_vel.norm());
      max_rolled = std::max(max_rolled, t.rolled[i].norm());
      max_height_error = std::max(max_height_error, std::abs(t.feet_world[i].z() - c.foot_radius));
    }
  }
  EXPECT_LT(max_slip, 1e-9);
  EXPECT_LT(max_height_error, 1e-12);
  EXPECT_GT(max_roll_speed, 1e-3);  // m/s: the feet do roll
  EXPECT_GT(max_rolled, 2e-3);
  std::cout << "rolling speed up to " << max_roll_speed << " m/s, centres displaced up to " << max_rolled * 1e3
            << " mm\n";
}

TEST(FootRolling, PointFeetStayAtTheirFootholds) {
  const std::vector<synth::Sample> s = generate(shift_config(Eigen::Vector3d(0.05, 0.0, 0.0), false, false), 2.0);
  for (const synth::Sample& smp : s)
    for (int i = 0; i < hm::kNumLegs; ++i) {
      EXPECT_EQ(smp.truth.rolled[i], Eigen::Vector3d::Zero());
      EXPECT_EQ(smp.truth.feet_world[i], s.front().truth.feet_world[i]);
    }
}

// ------------------------------------------------------- filter

// The known foot velocity moves the stance foot states only, by u dt, and
// leaves the covariance as it is.
TEST(FootRolling, FilterPredictionMovesTheStanceFeetByTheInput) {
  he::EstimatorParams p;
  const Eigen::Vector3d g(0, 0, -9.81);
  he::LegOdometryFilter a(p, g), b(p, g);
  std::array<Eigen::Vector3d, hm::kNumLegs> feet;
  for (int i = 0; i < hm::kNumLegs; ++i) feet[i] = Eigen::Vector3d(0.3 * (i % 2 ? -1 : 1), 0.2 * i, -0.6);
  a.initialise(Eigen::Vector3d(0.1, 0.2, 0.6), Eigen::Vector3d(0.01, 0, 0), feet);
  b.initialise(Eigen::Vector3d(0.1, 0.2, 0.6), Eigen::Vector3d(0.01, 0, 0), feet);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d f(0.1, -0.2, 9.7);
  const hm::StanceSet stance{true, false, true, true};
  std::array<Eigen::Vector3d, hm::kNumLegs> u;
  for (int i = 0; i < hm::kNumLegs; ++i) u[i] = Eigen::Vector3d(0.004 * (i + 1), -0.002, 0.0);
  const double dt = 0.002;
  a.predict(R, f, stance, dt, &u);
  b.predict(R, f, stance, dt);
  EXPECT_TRUE(a.covariance() == b.covariance());
  EXPECT_LT((a.position() - b.position()).norm(), 1e-15);
  EXPECT_LT((a.velocity() - b.velocity()).norm(), 1e-15);
  for (int i = 0; i < hm::kNumLegs; ++i) {
    const Eigen::Vector3d expected = b.foot(i) + (stance[i] ? Eigen::Vector3d(dt * u[i]) : Eigen::Vector3d::Zero());
    EXPECT_LT((a.foot(i) - expected).norm(), 1e-15) << i;
  }
}

// ------------------------------------------------------- estimator

// Without noise: the trunk shifts 10 cm forward and back (then 6 cm
// sideways too); with the compensation the base follows the truth to a
// fraction of a millimetre, without it the error is that of the rolled
// centres.
TEST(FootRolling, TrunkShiftWithoutNoise) {
  const std::vector<synth::Sample> s = generate(shift_config(Eigen::Vector3d(0.05, 0.03, 0.0), false), 10.5);
  const ShiftErrors on = run_shift(s, true), off = run_shift(s, false);
  std::cout << "compensated:   " << on << "\nuncompensated: " << off << "\n";
  EXPECT_GT(on.rolled_max, 3e-3);
  EXPECT_LT(on.position_max, 5e-4);
  EXPECT_LT(on.feet_max, 5e-4);
  EXPECT_LT(on.velocity_rms, 1e-3);
  EXPECT_GT(off.position_xy_max, 3e-3);
}

// With the simulator-level noise and biases. The absolute position is
// unobservable: over 10 s the noise alone lets it wander by 1.7 to 3 mm
// depending on the seed (seed 1: 1.8 mm), with or without a shift. So (a)
// seed 1, absolute: < 2 mm compensated, > 3 mm not (measured 1.8 and 3.3-3.7 mm);
// (b) seeds 1-3, the error minus that of a run standing still with the same
// noise sequence: the rolling's share (measured < 0.1 mm compensated, 3.5 to
// 4.6 mm not).
TEST(FootRolling, TrunkShiftWithNoise) {
  for (unsigned seed : {1u, 2u, 3u}) {
    synth::Config still = shift_config(Eigen::Vector3d::Zero(), true);
    still.seed = seed;
    const std::vector<synth::Sample> s0 = generate(still, 10.5);
    const ShiftErrors still_on = run_shift(s0, true), still_off = run_shift(s0, false);
    for (const Eigen::Vector3d& amplitude :
         {Eigen::Vector3d(0.05, 0.0, 0.0), Eigen::Vector3d(0.0, 0.05, 0.0), Eigen::Vector3d(0.05, 0.03, 0.0)}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << ", shift " << 2 * amplitude.transpose());
      synth::Config c = shift_config(amplitude, true);
      c.seed = seed;
      const std::vector<synth::Sample> s = generate(c, 10.5);
      const ShiftErrors on = run_shift(s, true), off = run_shift(s, false);
      const double rolling_on = max_xy_difference(on, still_on), rolling_off = max_xy_difference(off, still_off);
      std::cout << "seed " << seed << ", shift " << 2 * amplitude.transpose()
                << " m (still: " << still_on.position_xy_max * 1e3 << " mm xy):\n  compensated:   " << on
                << ", of it rolling " << rolling_on * 1e3 << " mm\n  uncompensated: " << off << ", of it rolling "
                << rolling_off * 1e3 << " mm\n";
      if (seed == 1) {
        EXPECT_LT(on.position_xy_max, 2e-3);
        EXPECT_GT(off.position_xy_max, 3e-3);
      }
      EXPECT_LT(rolling_on, 3e-4);
      EXPECT_GT(rolling_off, 3e-3);
    }
  }
}

// Point feet (no rolling in the data) with the compensation switched off:
// the estimator of before.
TEST(FootRolling, PointFeetWithoutCompensation) {
  const std::vector<synth::Sample> s = generate(shift_config(Eigen::Vector3d(0.05, 0.03, 0.0), false, false), 10.5);
  const ShiftErrors off = run_shift(s, false);
  std::cout << "point feet, uncompensated: " << off << "\n";
  EXPECT_LT(off.position_max, 5e-4);
}

}  // namespace
