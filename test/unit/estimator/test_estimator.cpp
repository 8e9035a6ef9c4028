// The estimator on synthetic data generated from the model (synthetic_robot.hpp):
// accuracy with realistic noise and biases, contacts, support line,
// initialisation, convergence, reset and rejection of bad input.
#include <limits>

#include "estimator_test_util.hpp"

namespace {

using namespace esttest;

constexpr int LF = 0, RF = 1, LH = 2, RH = 3;

synth::Config sway_config(bool imu_orientation, unsigned seed = 1) {
  synth::Config c;
  c.noise = synth::Noise::realistic();
  c.imu_has_orientation = imu_orientation;
  c.seed = seed;
  c.start_delay_s = 0.5;  // standing still at start-up
  return c;
}

std::vector<synth::Sample> generate(const synth::Config& c, double duration_s) {
  synth::SyntheticRobot robot(hyq_model(), c);
  return robot.generate(static_cast<int>(std::lround(duration_s / c.dt)));
}

void expect_same_output(const he::EstimatorOutput& a, const he::EstimatorOutput& b) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.converged, b.converged);
  EXPECT_TRUE(a.position == b.position) << a.position.transpose() << " vs " << b.position.transpose();
  EXPECT_TRUE(a.orientation.coeffs() == b.orientation.coeffs());
  EXPECT_TRUE(a.linear_velocity == b.linear_velocity);
  EXPECT_TRUE(a.angular_velocity == b.angular_velocity);
  EXPECT_TRUE(a.com_position == b.com_position);
  EXPECT_TRUE(a.com_velocity == b.com_velocity);
  for (int i = 0; i < hm::kNumLegs; ++i) {
    EXPECT_TRUE(a.feet_position_world[i] == b.feet_position_world[i]);
    EXPECT_TRUE(a.feet_position_base[i] == b.feet_position_base[i]);
    EXPECT_TRUE(a.foot_force_world[i] == b.foot_force_world[i]);
  }
  EXPECT_EQ(a.contact, b.contact);
  EXPECT_EQ(a.support_line_valid, b.support_line_valid);
  EXPECT_TRUE(a.support_line[0] == b.support_line[0] && a.support_line[1] == b.support_line[1]);
  EXPECT_TRUE(a.gyro_bias == b.gyro_bias);
  EXPECT_TRUE(a.accel_bias == b.accel_bias);
}

// ---------------------------------------------------------------- accuracy

TEST(EstimatorSway, WithImuOrientation) {
  // 20 s of sway on four feet, realistic noise, gyro and accelerometer bias.
  const auto samples = generate(sway_config(true), 20.0);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  const RunStats s = run(est, samples, 1.0);
  std::cout << "  " << s << "\n";
  EXPECT_EQ(s.rejected, 0);
  EXPECT_LT(s.orientation_rms_deg, 0.2);
  EXPECT_LT(s.velocity_rms, 0.02);
  EXPECT_LT(s.angular_velocity_rms, 0.012);  // gyro noise 0.005 per axis: 0.0087
  EXPECT_LT(s.position_final_error, 0.01);   // drift over 20 s
  EXPECT_LT(s.position_rms, 0.01);
  EXPECT_LT(s.com_max, 0.01);
  EXPECT_LT(s.com_velocity_rms, 0.02);
  EXPECT_LT(s.feet_world_rms, 0.01);
  EXPECT_TRUE(s.converged_at_end);
  EXPECT_GE(s.first_converged_t, 0.5);  // converge_time_s
  EXPECT_LT(s.first_converged_t, 1.0);
  EXPECT_LT((s.gyro_bias_final - sway_config(true).noise.gyro_bias).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((s.accel_bias_final - sway_config(true).noise.accel_bias).cwiseAbs().maxCoeff(), 0.01);
}

TEST(EstimatorSway, NearlyExactWithoutNoise) {
  // Noise-free sensors, a faster and larger sway: what is left are the
  // filters' lags, so the model-derived outputs (CoM, feet, velocities) must
  // match closely; catches frame and sign slips that noise would hide.
  for (bool imu : {true, false}) {
    synth::Config c = sway_config(imu);
    c.noise = synth::Noise{};
    c.rpy_amplitude = Eigen::Vector3d(0.08, 0.06, 0.1);
    c.rpy_frequency = Eigen::Vector3d(0.7, 0.9, 0.5);
    const auto samples = generate(c, 6.0);
    he::Estimator est(hyq_model(), he::EstimatorParams{});
    const RunStats s = run(est, samples, 1.0);
    std::cout << "  imu orientation " << imu << ": " << s << "\n";
    EXPECT_LT(s.orientation_rms_deg, 0.03);
    EXPECT_LT(s.angular_velocity_rms, 5e-4);
    EXPECT_LT(s.velocity_rms, 1e-3);
    EXPECT_LT(s.position_rms, 5e-4);
    EXPECT_LT(s.com_rms, 5e-4);
    EXPECT_LT(s.com_velocity_rms, 1e-3);
    EXPECT_LT(s.feet_world_rms, 5e-4);
  }
}

TEST(EstimatorSway, WithoutImuOrientation) {
  // No IMU orientation: gravity (accelerometer) for the tilt, the footholds
  // for the yaw. A horizontal accelerometer bias is indistinguishable from a
  // tilt (next test), so the bias is vertical here; the gyro bias is the full one.
  synth::Config c = sway_config(false);
  c.noise.accel_bias = Eigen::Vector3d(0.0, 0.0, 0.05);
  const auto samples = generate(c, 20.0);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  const RunStats s = run(est, samples, 5.0);  // after the gyro bias has settled
  std::cout << "  " << s << "\n";
  EXPECT_LT(s.orientation_rms_deg, 0.2);
  EXPECT_LT(s.yaw_rms_deg, 0.2);
  EXPECT_LT(s.velocity_rms, 0.02);
  EXPECT_LT(s.angular_velocity_rms, 0.012);
  EXPECT_LT(s.position_final_error, 0.01);
  EXPECT_LT(s.com_max, 0.01);
  EXPECT_LT(s.feet_world_rms, 0.01);
  EXPECT_TRUE(s.converged_at_end);
}

TEST(EstimatorSway, WithoutImuOrientationHorizontalAccelBiasBecomesTilt) {
  // The physics of any accelerometer-levelled estimator: a horizontal
  // accelerometer bias b_h tilts the estimate by atan(|b_h| / g) (the
  // direction is unobservable from a quasi-static base), nothing more.
  const synth::Config c = sway_config(false);
  const auto samples = generate(c, 20.0);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  const RunStats s = run(est, samples, 5.0);
  std::cout << "  " << s << "\n";
  const double expected_tilt_deg = std::atan(c.noise.accel_bias.head<2>().norm() / 9.81) * kDeg;
  EXPECT_NEAR(s.tilt_rms_deg, expected_tilt_deg, 0.1);
  EXPECT_LT(s.yaw_rms_deg, 0.2);
  EXPECT_LT(s.velocity_rms, 0.02);
  EXPECT_LT(s.com_max, 0.015);
}

TEST(GyroBias, ConvergesWithoutImuOrientation) {
  // Per-axis biases of both signs: roll/pitch rate biases from gravity, the
  // yaw-rate bias from the footholds.
  for (const Eigen::Vector3d& bias : {Eigen::Vector3d(0.01, -0.01, 0.01), Eigen::Vector3d(-0.03, 0.02, -0.04)}) {
    synth::Config c = sway_config(false, 7);
    c.noise.gyro_bias = bias;
    c.noise.accel_bias.setZero();
    const auto samples = generate(c, 20.0);
    he::Estimator est(hyq_model(), he::EstimatorParams{});
    const RunStats s = run(est, samples, 10.0);
    std::cout << "  bias " << bias.transpose() << ": " << s << "\n";
    EXPECT_LT((s.gyro_bias_final - bias).cwiseAbs().maxCoeff(), 1e-3) << s.gyro_bias_final.transpose();
    EXPECT_LT(s.orientation_rms_deg, 0.2);
  }
}

TEST(GyroBias, ConvergesWithImuOrientation) {
  synth::Config c = sway_config(true, 8);
  c.noise.gyro_bias = Eigen::Vector3d(-0.03, 0.02, -0.04);
  const auto samples = generate(c, 10.0);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  const RunStats s = run(est, samples, 3.0);
  EXPECT_LT((s.gyro_bias_final - c.noise.gyro_bias).cwiseAbs().maxCoeff(), 1e-3) << s.gyro_bias_final.transpose();
  EXPECT_LT(s.orientation_rms_deg, 0.2);
}

TEST(EstimatorWalk, DiagonalPairsSteppingForward) {
  // 20 s of a slow walk: the base moves forward at 5 cm/s with a small sway,
  // the diagonal pairs LF-RH and RF-LH swing in turn (0.4 s each, 5 cm steps):
  // the footholds are re-anchored at each touch-down.
  for (bool imu : {true, false}) {
    synth::Config c = sway_config(imu, 3);
    c.position_amplitude = Eigen::Vector3d(0.01, 0.015, 0.01);
    c.rpy_amplitude = Eigen::Vector3d(0.01, 0.01, 0.01);
    c.constant_velocity = Eigen::Vector3d(0.05, 0.0, 0.0);
    if (!imu) c.noise.accel_bias = Eigen::Vector3d(0.0, 0.0, 0.05);
    for (int k = 1; k < 20; ++k) {
      synth::FootSwing a{k + 0.1, k + 0.5, Eigen::Vector3d(0.05, 0.0, 0.0), 0.06};
      synth::FootSwing b{k + 0.6, k + 1.0, Eigen::Vector3d(0.05, 0.0, 0.0), 0.06};
      c.swings[LF].push_back(a);
      c.swings[RH].push_back(a);
      c.swings[RF].push_back(b);
      c.swings[LH].push_back(b);
    }
    const auto samples = generate(c, 20.0);
    he::Estimator est(hyq_model(), he::EstimatorParams{});
    int contact_mismatch = 0, line_mismatch = 0;
    double line_error = 0.0;
    const RunStats s = run(est, samples, 5.0, [&](const he::EstimatorOutput& o, const synth::Truth& t) {
      for (int i = 0; i < hm::kNumLegs; ++i) contact_mismatch += o.contact[i] != t.stance[i] ? 1 : 0;
      const bool pair_a = t.stance[RF] && t.stance[LH] && !t.stance[LF] && !t.stance[RH];
      const bool pair_b = t.stance[LF] && t.stance[RH] && !t.stance[RF] && !t.stance[LH];
      line_mismatch += o.support_line_valid != (pair_a || pair_b) ? 1 : 0;
      if (o.support_line_valid && (pair_a || pair_b)) {
        const int first = pair_a ? RF : LF, second = pair_a ? LH : RH;
        line_error = std::max(line_error, std::max((o.support_line[0] - t.feet_world[first]).norm(),
                                                   (o.support_line[1] - t.feet_world[second]).norm()));
      }
    });
    std::cout << "  imu orientation " << imu << ": " << s << "\n";
    // Touch-down and lift-off switch the force at once in the synthetic data:
    // one sample per event at most.
    EXPECT_LE(contact_mismatch, 4 * 19 * 2);
    EXPECT_LE(line_mismatch, 19 * 4);
    EXPECT_LT(line_error, 0.015);
    EXPECT_LT(s.orientation_rms_deg, 0.2);
    EXPECT_LT(s.velocity_rms, 0.02);
    EXPECT_LT(s.position_final_error, 0.02);  // 1 m walked
    EXPECT_LT(s.com_max, 0.02);
    EXPECT_TRUE(s.converged_at_end);
  }
}

// ---------------------------------------------------------------- contacts

TEST(Contact, FootForceEstimateMatchesTheAppliedForce) {
  const auto samples = generate(sway_config(true), 3.0);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  double max_error = 0.0;
  for (const synth::Sample& smp : samples) {
    ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
    if (smp.truth.t < 0.5) continue;
    for (int i = 0; i < hm::kNumLegs; ++i) {
      const Eigen::Vector3d truth(0.0, 0.0, smp.truth.normal_force[i]);
      max_error = std::max(max_error, (est.output().foot_force_world[i] - truth).norm());
    }
  }
  // ~208 N per foot; errors from encoder noise and the estimated state.
  EXPECT_LT(max_error, 10.0);
}

TEST(Contact, TheNormalForceIsTheWorldVertical) {
  // Base rolled by 0.2 rad: 100 N of vertical force are 98 N along the
  // base z axis. With the on threshold at 99 N the foot is in contact.
  synth::Config c = sway_config(true);
  c.noise = synth::Noise{};
  c.rpy_offset = Eigen::Vector3d(0.2, 0.0, 0.0);
  c.rpy_amplitude.setZero();
  c.normal_force = [](int, double, bool, int) { return 100.0; };
  const auto samples = generate(c, 0.5);
  he::EstimatorParams p;
  p.contact_force_on_n = 99.0;
  he::Estimator est(hyq_model(), p);
  for (const synth::Sample& smp : samples) {
    ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
    EXPECT_EQ(est.output().stance_count, 4) << smp.truth.t;
    for (int i = 0; i < hm::kNumLegs; ++i)
      EXPECT_LT((est.output().foot_force_world[i] - Eigen::Vector3d(0, 0, 100.0)).norm(), 0.5);
  }
}

TEST(Contact, LiftedFootDetectedWithinAFewSamples) {
  synth::Config c = sway_config(true);
  c.swings[LF].push_back({2.0, 2.4, Eigen::Vector3d(0.02, 0.0, 0.0), 0.06});
  const auto samples = generate(c, 4.0);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  double off_at = -1, on_at = -1;
  bool others_always = true;
  for (const synth::Sample& smp : samples) {
    ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
    const he::EstimatorOutput& o = est.output();
    const double t = smp.truth.t;
    if (t >= 2.0 && off_at < 0 && !o.contact[LF]) off_at = t;
    if (t >= 2.4 && on_at < 0 && o.contact[LF]) {
      on_at = t;
      // Touch-down re-anchors the foot state at its kinematic position.
      const Eigen::Vector3d relative = est.position_filter().foot(LF) - est.position_filter().position();
      EXPECT_LT((relative - o.orientation * o.feet_position_base[LF]).norm(), 1e-9);
    }
    if (t < 2.0 && t > 0.0) {
      EXPECT_TRUE(o.contact[LF]) << t;
    }
    if (t > 2.005 && t < 2.395) {
      EXPECT_FALSE(o.contact[LF]) << t;
    }
    others_always = others_always && o.contact[RF] && o.contact[LH] && o.contact[RH];
  }
  EXPECT_TRUE(others_always);
  EXPECT_GE(off_at, 2.0);
  EXPECT_LE(off_at, 2.003);
  EXPECT_GE(on_at, 2.4);
  EXPECT_LE(on_at, 2.403);
}

TEST(Contact, HysteresisBetweenTheThresholds) {
  // RF's force: 200 N, down to 0 N over 2 s, back up to 200 N over 2 s.
  he::EstimatorParams p;
  p.contact_force_on_n = 100.0;
  p.contact_force_off_n = 50.0;
  synth::Config c = sway_config(true);
  c.noise = synth::Noise{};  // exact forces, so the switching points are sharp
  const auto profile = [](double t) {
    if (t < 1.0) return 200.0;
    if (t < 3.0) return 200.0 - 100.0 * (t - 1.0);
    if (t < 5.0) return 100.0 * (t - 3.0);
    return 200.0;
  };
  c.normal_force = [&](int leg, double t, bool stance, int n) { return leg == RF ? profile(t) : 200.0; };
  const auto samples = generate(c, 6.0);
  he::Estimator est(hyq_model(), p);
  double off_at = -1, on_at = -1;
  for (const synth::Sample& smp : samples) {
    ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
    const bool contact = est.output().contact[RF];
    const double t = smp.truth.t;
    if (off_at < 0 && !contact) off_at = t;
    if (off_at >= 0 && on_at < 0 && contact) on_at = t;
  }
  // Off when the force falls below 50 N (t = 2.5 s), on when it rises above
  // 100 N (t = 4.0 s); between the thresholds the state is kept.
  EXPECT_NEAR(off_at, 2.5, 0.01);
  EXPECT_NEAR(on_at, 4.0, 0.01);
}

// ---------------------------------------------------------------- support line

TEST(SupportLine, ValidForExactlyOneDiagonalPair) {
  synth::Config c = sway_config(true);
  c.swings[LF].push_back({1.0, 1.5, Eigen::Vector3d::Zero(), 0.05});  // RF-LH-RH
  c.swings[LF].push_back({2.0, 2.5, Eigen::Vector3d::Zero(), 0.05});  // RF-LH
  c.swings[RH].push_back({2.0, 2.5, Eigen::Vector3d::Zero(), 0.05});
  c.swings[RF].push_back({3.0, 3.5, Eigen::Vector3d::Zero(), 0.05});  // LF-RH
  c.swings[LH].push_back({3.0, 3.5, Eigen::Vector3d::Zero(), 0.05});
  c.swings[RF].push_back({4.0, 4.5, Eigen::Vector3d::Zero(), 0.05});  // LF-RF: not diagonal
  c.swings[RH].push_back({4.0, 4.5, Eigen::Vector3d::Zero(), 0.05});
  const auto samples = generate(c, 5.0);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  for (const synth::Sample& smp : samples) {
    ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
    const he::EstimatorOutput& o = est.output();
    const double t = smp.truth.t;
    const auto inside = [&](double a, double b) { return t > a + 0.005 && t < b - 0.005; };
    if (inside(2.0, 2.5)) {
      ASSERT_TRUE(o.support_line_valid) << t;
      EXPECT_LT((o.support_line[0] - smp.truth.feet_world[RF]).norm(), 0.01);
      EXPECT_LT((o.support_line[1] - smp.truth.feet_world[LH]).norm(), 0.01);
    } else if (inside(3.0, 3.5)) {
      ASSERT_TRUE(o.support_line_valid) << t;
      EXPECT_LT((o.support_line[0] - smp.truth.feet_world[LF]).norm(), 0.01);
      EXPECT_LT((o.support_line[1] - smp.truth.feet_world[RH]).norm(), 0.01);
    } else if (inside(0.0, 2.0) || inside(4.0, 4.5) || inside(4.5, 5.0)) {
      EXPECT_FALSE(o.support_line_valid) << t;
    }
  }
}

// ---------------------------------------------------------------- initialisation

TEST(Initialisation, PoseFromTheImuAndTheStanceFeet) {
  synth::Config c = sway_config(true);
  c.noise = synth::Noise{};
  c.rpy_amplitude.setZero();
  synth::SyntheticRobot robot(hyq_model(), c);
  synth::Sample s = robot.sample(0);
  // A tilted, yawed IMU orientation is taken as it is.
  s.input.imu_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  he::EstimatorParams p;
  p.initial_position_xy = Eigen::Vector2d(1.0, -2.0);
  he::Estimator est(hyq_model(), p);
  ASSERT_FALSE(est.initialised());
  ASSERT_EQ(est.step(s.input), he::StepVerdict::Ok);
  ASSERT_TRUE(est.initialised());
  const he::EstimatorOutput& o = est.output();
  EXPECT_LT(synth::angle_between(o.orientation, s.input.imu_orientation), 1e-12);
  EXPECT_DOUBLE_EQ(o.position.x(), 1.0);
  EXPECT_DOUBLE_EQ(o.position.y(), -2.0);
  EXPECT_NEAR(o.position.z(), robot.initial_height(), 1e-9);
  for (int i = 0; i < hm::kNumLegs; ++i) {
    EXPECT_TRUE(o.contact[i]);
    EXPECT_NEAR(o.feet_position_world[i].z(), p.foot_radius, 1e-9);  // ground at z = 0
  }
  EXPECT_TRUE(o.linear_velocity.isZero());
  EXPECT_FALSE(o.converged);
}

TEST(Initialisation, TiltFromGravityWithoutImuOrientation) {
  synth::Config c = sway_config(false);
  c.noise = synth::Noise{};
  c.start_delay_s = 1.0;
  c.rpy_amplitude.setZero();
  synth::SyntheticRobot robot(hyq_model(), c);
  synth::Sample s = robot.sample(0);
  // Rotate the whole robot: the accelerometer sees gravity in a tilted base.
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 0).normalized()));
  s.input.accel = tilt.conjugate() * s.input.accel;
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  ASSERT_EQ(est.step(s.input), he::StepVerdict::Ok);
  const Eigen::Quaterniond q = est.output().orientation;
  double tilt_err, yaw;
  tilt_yaw_error(q, tilt, tilt_err, yaw);
  EXPECT_LT(tilt_err, 1e-9);
  const Eigen::Vector3d rpy = hm::rotation_to_rpy(q.toRotationMatrix());
  EXPECT_NEAR(rpy.z(), 0.0, 1e-12);
}

TEST(Initialisation, AllFeetGiveTheHeightWhenNoneIsInContact) {
  synth::Config c = sway_config(true);
  c.noise = synth::Noise{};
  c.normal_force = [](int, double, bool, int) { return 0.0; };  // robot held in the air
  synth::SyntheticRobot robot(hyq_model(), c);
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  ASSERT_EQ(est.step(robot.sample(0).input), he::StepVerdict::Ok);
  EXPECT_EQ(est.output().stance_count, 0);
  EXPECT_NEAR(est.output().position.z(), robot.initial_height(), 1e-9);
}

// ---------------------------------------------------------------- convergence, reset

TEST(Converged, NotBeforeTheOrientationAlignmentIsOver) {
  he::EstimatorParams p;
  p.converge_time_s = 0.2;
  p.alignment_s = 0.6;
  he::EstimatorParams without = p;
  without.alignment_s = 0.0;
  const auto samples = generate(sway_config(true), 1.0);
  he::Estimator est(hyq_model(), p), control(hyq_model(), without);
  bool control_converged_early = false;
  for (const synth::Sample& smp : samples) {
    ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
    ASSERT_EQ(control.step(smp.input), he::StepVerdict::Ok);
    if (smp.truth.t < 0.599) {
      EXPECT_FALSE(est.output().converged) << smp.truth.t;
      control_converged_early |= control.output().converged;
    }
    if (smp.truth.t > 0.601) {
      EXPECT_TRUE(est.output().converged) << smp.truth.t;
    }
  }
  EXPECT_TRUE(control_converged_early);  // the alignment is what held it back
}

TEST(Converged, AfterTheConvergeTimeOnTwoOrMoreFeet) {
  he::EstimatorParams p;
  p.converge_time_s = 1.0;
  {
    const auto samples = generate(sway_config(true), 2.0);
    he::Estimator est(hyq_model(), p);
    for (const synth::Sample& smp : samples) {
      ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
      if (smp.truth.t < 0.999) {
        EXPECT_FALSE(est.output().converged) << smp.truth.t;
      }
      if (smp.truth.t > 1.001) {
        EXPECT_TRUE(est.output().converged) << smp.truth.t;
      }
    }
    est.reset();
    EXPECT_FALSE(est.output().converged);
    EXPECT_FALSE(est.initialised());
  }
  {
    // Only LF carries weight: one stance foot is not enough.
    synth::Config c = sway_config(true);
    c.normal_force = [](int leg, double, bool, int) { return leg == LF ? 800.0 : 0.0; };
    const auto samples = generate(c, 2.0);
    he::Estimator est(hyq_model(), p);
    for (const synth::Sample& smp : samples) {
      ASSERT_EQ(est.step(smp.input), he::StepVerdict::Ok);
      EXPECT_EQ(est.output().stance_count, 1);
      EXPECT_FALSE(est.output().converged);
    }
    EXPECT_DOUBLE_EQ(est.stance_time(), 0.0);
  }
  {
    // A too strict covariance threshold keeps it false.
    he::EstimatorParams strict = p;
    strict.converge_velocity_var = 1e-12;
    const auto samples = generate(sway_config(true), 2.0);
    he::Estimator est(hyq_model(), strict);
    for (const synth::Sample& smp : samples) est.step(smp.input);
    EXPECT_FALSE(est.output().converged);
  }
}

TEST(Reset, ReinitialisesLikeAFreshEstimator) {
  const auto first = generate(sway_config(true, 11), 3.0);
  synth::Config other = sway_config(false, 12);
  other.position_amplitude *= 0.5;
  synth::SyntheticRobot robot(hyq_model(), other);
  robot.set_stamp_offset(1000000000000);  // a new backend session: another time line
  const auto second = robot.generate(2000);

  he::EstimatorParams p;
  p.alignment_s = 0.3;  // aligns again after the reset
  he::Estimator used(hyq_model(), p);
  for (const synth::Sample& s : first) used.step(s.input);
  ASSERT_TRUE(used.output().converged);
  used.reset();
  EXPECT_FALSE(used.initialised());
  he::Estimator fresh(hyq_model(), p);
  for (const synth::Sample& s : second) {
    ASSERT_EQ(used.step(s.input), he::StepVerdict::Ok);
    ASSERT_EQ(fresh.step(s.input), he::StepVerdict::Ok);
  }
  expect_same_output(used.output(), fresh.output());
  EXPECT_TRUE(used.position_filter().covariance() == fresh.position_filter().covariance());
}

// ---------------------------------------------------------------- bad input

TEST(Reject, NonFiniteSampleLeavesTheFilterAsIfItWereSkipped) {
  const auto samples = generate(sway_config(true, 5), 1.5);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<std::function<void(he::EstimatorInput&)>> corruptions = {
      [&](he::EstimatorInput& in) { in.q[4] = nan; },
      [&](he::EstimatorInput& in) { in.qd[11] = inf; },
      [&](he::EstimatorInput& in) { in.tau[0] = -inf; },
      [&](he::EstimatorInput& in) { in.gyro.y() = nan; },
      [&](he::EstimatorInput& in) { in.accel.z() = nan; },
      [&](he::EstimatorInput& in) { in.imu_orientation.x() = nan; },
  };
  const size_t bad = 700;
  he::Estimator skipped(hyq_model(), he::EstimatorParams{});
  for (size_t k = 0; k < samples.size(); ++k)
    if (k != bad) {
      ASSERT_EQ(skipped.step(samples[k].input), he::StepVerdict::Ok);
    }
  for (size_t c = 0; c < corruptions.size(); ++c) {
    SCOPED_TRACE(c);
    he::Estimator est(hyq_model(), he::EstimatorParams{});
    for (size_t k = 0; k < samples.size(); ++k) {
      if (k == bad) {
        he::EstimatorInput in = samples[k].input;
        corruptions[c](in);
        const he::EstimatorOutput before = est.output();
        EXPECT_EQ(est.step(in), he::StepVerdict::Rejected);
        EXPECT_EQ(est.last_reject_reason(), he::RejectReason::NonFinite);
        expect_same_output(est.output(), before);
        continue;
      }
      ASSERT_EQ(est.step(samples[k].input), he::StepVerdict::Ok);
    }
    expect_same_output(est.output(), skipped.output());
    EXPECT_TRUE(est.position_filter().covariance() == skipped.position_filter().covariance());
  }
  // Also before initialisation: a NaN first sample does not initialise.
  he::Estimator est(hyq_model(), he::EstimatorParams{});
  he::EstimatorInput in = samples[0].input;
  in.accel.x() = nan;
  EXPECT_EQ(est.step(in), he::StepVerdict::Rejected);
  EXPECT_FALSE(est.initialised());
}

TEST(Reject, BadStampsAndQuaternions) {
  const auto samples = generate(sway_config(true, 6), 1.0);
  he::EstimatorParams p;
  he::Estimator est(hyq_model(), p), reference(hyq_model(), p);
  for (size_t k = 0; k < 500; ++k) {
    ASSERT_EQ(est.step(samples[k].input), he::StepVerdict::Ok);
    ASSERT_EQ(reference.step(samples[k].input), he::StepVerdict::Ok);
  }
  he::EstimatorInput in = samples[500].input;
  const int64_t last = samples[499].input.stamp_ns;
  struct Case {
    int64_t stamp;
    double quat_scale;
    bool has_orientation;
    he::RejectReason reason;
  };
  const Case cases[] = {
      {last, 1.0, true, he::RejectReason::NonPositiveDt},                               // same stamp
      {last - 1000000, 1.0, true, he::RejectReason::NonPositiveDt},                     // back in time
      {last + static_cast<int64_t>(0.051e9), 1.0, true, he::RejectReason::DtTooLarge},  // > max_dt_s
      {in.stamp_ns, 1.0 + 2e-3, true, he::RejectReason::BadQuaternion},                 // not unit
      {in.stamp_ns, 0.0, true, he::RejectReason::BadQuaternion},                        // zero
  };
  for (const Case& c : cases) {
    he::EstimatorInput bad = in;
    bad.stamp_ns = c.stamp;
    bad.imu_orientation.coeffs() *= c.quat_scale;
    bad.imu_has_orientation = c.has_orientation;
    EXPECT_EQ(est.step(bad), he::StepVerdict::Rejected);
    EXPECT_EQ(est.last_reject_reason(), c.reason) << he::to_string(est.last_reject_reason());
    expect_same_output(est.output(), reference.output());
  }
  // A slightly non-unit quaternion within the tolerance is normalised and
  // accepted; an unused (has_orientation false) one is not checked.
  he::EstimatorInput ok = in;
  ok.imu_orientation.coeffs() *= 1.0 + 5e-4;
  EXPECT_EQ(est.step(ok), he::StepVerdict::Ok);
  EXPECT_EQ(est.last_reject_reason(), he::RejectReason::None);
  he::EstimatorInput unused = samples[501].input;
  unused.imu_has_orientation = false;
  unused.imu_orientation.coeffs() *= 3.0;
  EXPECT_EQ(est.step(unused), he::StepVerdict::Ok);
}

TEST(Params, InvalidParamsAreRefused) {
  EXPECT_STREQ(he::validate_params(he::EstimatorParams{}), "");
  he::EstimatorParams p;
  p.contact_force_off_n = p.contact_force_on_n;
  EXPECT_STRNE(he::validate_params(p), "");
  EXPECT_THROW(he::Estimator(hyq_model(), p), std::invalid_argument);
  p = he::EstimatorParams{};
  p.odometry_velocity_noise = -1.0;
  EXPECT_THROW(he::Estimator(hyq_model(), p), std::invalid_argument);
  p = he::EstimatorParams{};
  p.max_dt_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(he::Estimator(hyq_model(), p), std::invalid_argument);
  p = he::EstimatorParams{};
  p.alignment_s = -0.1;
  EXPECT_THROW(he::Estimator(hyq_model(), p), std::invalid_argument);
  p = he::EstimatorParams{};
  p.alignment_gain_factor = 0.5;
  EXPECT_THROW(he::Estimator(hyq_model(), p), std::invalid_argument);
  const hm::Model weightless = hyq_model().with_gravity(Eigen::Vector3d::Zero());
  EXPECT_THROW(he::Estimator(weightless, he::EstimatorParams{}), std::invalid_argument);
}

TEST(Params, CopyImuOrientation) {
  he::EstimatorParams p;
  p.copy_imu_orientation = true;
  const auto samples = generate(sway_config(true), 3.0);
  he::Estimator est(hyq_model(), p);
  for (const synth::Sample& s : samples) {
    ASSERT_EQ(est.step(s.input), he::StepVerdict::Ok);
    EXPECT_LT(synth::angle_between(est.output().orientation, s.input.imu_orientation), 1e-12);
  }
  // The bias is still estimated against it.
  EXPECT_LT((est.output().gyro_bias - sway_config(true).noise.gyro_bias).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(Params, JointDampingIsSubtractedFromTheMeasuredTorque) {
  // The synthetic torques include D qd as the simulator's do; without the
  // subtraction the force estimate carries J^-T D qd.
  synth::Config c = sway_config(true);
  c.noise = synth::Noise{};
  c.position_amplitude *= 3.0;  // faster joints
  const auto samples = generate(c, 2.0);
  double err_with = 0.0, err_without = 0.0;
  for (bool subtract : {true, false}) {
    he::EstimatorParams p;
    p.subtract_joint_damping = subtract;
    he::Estimator est(hyq_model(), p);
    double& err = subtract ? err_with : err_without;
    for (const synth::Sample& s : samples) {
      est.step(s.input);
      for (int i = 0; i < hm::kNumLegs; ++i)
        err = std::max(err, std::abs(est.output().foot_force_world[i].z() - s.truth.normal_force[i]));
    }
  }
  EXPECT_LT(err_with, 1.0);
  EXPECT_GT(err_without, 2.0 * err_with);
}

}  // namespace
