// The parts of the estimator on their own: rotation helpers, foot force,
// contact hysteresis, the orientation filter and the position filter.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <random>

#include "estimator_test_util.hpp"

namespace {

using namespace esttest;

Eigen::Vector3d random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

// ---------------------------------------------------------------- rotations

TEST(Rotation, VectorAndQuaternionRoundTrip) {
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d w = random_vector(rng, 1.8);
    if (k % 3 == 0) w *= 1e-9;  // the small-angle branch
    const Eigen::Quaterniond q = he::quaternion_from_rotation_vector(w);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((he::rotation_vector(q) - w).norm(), 1e-12 * std::max(1.0, w.norm())) << w.transpose();
    EXPECT_LT((he::rotation_vector(Eigen::Quaterniond(-q.coeffs())) - w).norm(), 1e-12) << "q and -q";
    const Eigen::AngleAxisd aa(q);
    if (w.norm() > 1e-6) {
      EXPECT_NEAR(aa.angle(), w.norm(), 1e-12);
    }
  }
}

TEST(Rotation, OrientationFromGravityLevelsTheAccelerometer) {
  std::mt19937 rng(2);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d rpy(random_vector(rng, 1.2).x(), random_vector(rng, 1.2).y(), random_vector(rng, 3.0).z());
    const Eigen::Matrix3d R = hm::rpy_to_rotation(rpy);
    const Eigen::Vector3d f = R.transpose() * Eigen::Vector3d(0, 0, 9.81);
    const Eigen::Quaterniond q = he::orientation_from_gravity(f);
    EXPECT_LT((q * f - Eigen::Vector3d(0, 0, 9.81)).norm(), 1e-12);  // levelled
    const Eigen::Vector3d rpy_est = hm::rotation_to_rpy(q.toRotationMatrix());
    EXPECT_NEAR(rpy_est.x(), rpy.x(), 1e-12);
    EXPECT_NEAR(rpy_est.y(), rpy.y(), 1e-12);
    EXPECT_NEAR(rpy_est.z(), 0.0, 1e-12);  // yaw 0
  }
}

// ---------------------------------------------------------------- foot force

TEST(FootForce, InvertsTheLegJacobianTranspose) {
  std::mt19937 rng(3);
  const hm::JointVector home = hm::home_joint_positions();
  for (hm::Leg leg : hm::kAllLegs) {
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d q = home.segment<3>(3 * hm::leg_index(leg)) + random_vector(rng, 0.3);
      const Eigen::Matrix3d J = hm::leg_jacobian(hyq_model(), leg, q).J;
      const Eigen::Vector3d f = random_vector(rng, 300.0), h = random_vector(rng, 20.0);
      const Eigen::Vector3d tau = h - J.transpose() * f;
      const Eigen::Vector3d f_est = he::estimate_foot_force(J, tau, h, 1e-3);
      EXPECT_LT((f_est - f).norm(), 1e-3 * f.norm()) << hm::leg_name(leg);
    }
  }
}

TEST(FootForce, BoundedAtASingularLeg) {
  // Stretched knee: J is rank 2. The damped inverse stays finite and bounded.
  Eigen::Vector3d q(0.0, 0.3, 0.0);
  const Eigen::Matrix3d J = hm::leg_jacobian(hyq_model(), hm::Leg::LF, q).J;
  const Eigen::Vector3d f = he::estimate_foot_force(J, Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Vector3d::Zero(), 1e-3);
  EXPECT_TRUE(f.allFinite());
  EXPECT_LT(f.norm(), 1e4);
}

// ---------------------------------------------------------------- contact hysteresis

TEST(ContactDetector, SwitchesOnAboveOnAndOffBelowOff) {
  he::ContactDetector cd(100.0, 50.0);
  cd.initialise({120.0, 80.0, 40.0, 101.0});
  EXPECT_EQ(cd.contact(), (hm::StanceSet{true, false, false, true}));  // no history: above on
  const double seq[] = {90, 60, 51, 49, 60, 99, 101, 99, 50, 49.9};
  const bool expect[] = {true, true, true, false, false, false, true, true, true, false};
  for (size_t k = 0; k < std::size(seq); ++k) {
    cd.update({seq[k], 0.0, 0.0, 200.0});
    EXPECT_EQ(cd.contact()[0], expect[k]) << "sample " << k << " force " << seq[k];
    EXPECT_FALSE(cd.contact()[1]);
    EXPECT_TRUE(cd.contact()[3]);
  }
  cd.reset();
  EXPECT_EQ(cd.contact(), (hm::StanceSet{false, false, false, false}));
}

// ---------------------------------------------------------------- orientation filter

TEST(ImuAtBase, UndoesTheMountAndTheLeverArm) {
  // A unit rotated 90 deg about z and 0.2 m out on x, the trunk turning at
  // w and speeding up at alpha, its origin at rest: the sample the unit
  // gives, moved back to the base, is gravity's reaction and the base rates.
  const Eigen::Quaterniond mount(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d r(0.2, 0.0, 0.0), w(0.3, -0.4, 2.0), alpha(1.0, 2.0, 5.0), w_before = w - 0.001 * alpha;
  const Eigen::Vector3d f_base(0.0, 0.0, 9.81);  // level, origin still
  he::EstimatorInput in;
  in.imu_mount_position = r;
  in.imu_mount_orientation = mount;
  in.gyro = mount.conjugate() * w;
  in.accel = mount.conjugate() * (f_base + alpha.cross(r) + w.cross(w.cross(r)));
  in.imu_orientation = mount;  // the base is level with yaw 0
  const he::BaseImu b = he::imu_at_base(in, &w_before, 0.001);
  EXPECT_LT((b.gyro - w).norm(), 1e-12);
  EXPECT_LT((b.accel - f_base).norm(), 1e-9);
  EXPECT_LT(synth::angle_between(b.orientation, Eigen::Quaterniond::Identity()), 1e-12);
  // without the previous sample the tangential term alpha x r stays
  const he::BaseImu first = he::imu_at_base(in, nullptr, 0.001);
  EXPECT_LT((first.accel - (f_base + alpha.cross(r))).norm(), 1e-9);
}

TEST(OrientationFilter, GyroBiasAgainstAMeasuredOrientation) {
  he::EstimatorParams p;
  const Eigen::Vector3d g = hyq_model().gravity();
  he::OrientationFilter f(p, g);
  const Eigen::Vector3d bias(0.02, -0.03, 0.01), omega(0.3, -0.2, 0.5);
  f.initialise(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), -g);
  Eigen::Quaterniond truth = Eigen::Quaterniond::Identity();
  const double dt = 0.001;
  for (int k = 0; k < 10000; ++k) {
    truth = (truth * he::quaternion_from_rotation_vector(omega * dt)).normalized();
    f.predict(omega + bias, dt);
    f.correct_with_orientation(truth, dt);
  }
  EXPECT_LT((f.gyro_bias() - bias).norm(), 1e-5);
  EXPECT_LT(synth::angle_between(f.orientation(), truth), 1e-6);
  EXPECT_LT((f.angular_velocity(omega + bias) - omega).norm(), 1e-5);
}

// A standing base with a 0.01 rad/s gyro bias (the simulator's roll bias):
// after 0.5 s the nominal gains (double pole at 2/s) have learnt only a
// quarter of it, the alignment (the poles 5x faster for those 0.5 s) all but
// 4 %; afterwards the nominal gains hold it.
TEST(OrientationFilter, AlignmentLearnsTheGyroBiasBeforeTheNominalGainsTakeOver) {
  const Eigen::Vector3d g = hyq_model().gravity(), bias(0.01, -0.008, 0.006);
  const Eigen::Quaterniond truth = Eigen::Quaterniond::Identity();
  const double dt = 0.001;
  auto unlearnt_after = [&](const he::EstimatorParams& p, double t_s, bool* aligned_at_0_499) {
    he::OrientationFilter f(p, g);
    f.initialise(truth, Eigen::Vector3d::Zero(), -g);
    const int n = static_cast<int>(std::lround(t_s / dt));
    for (int k = 0; k < n; ++k) {
      f.predict(bias, dt);
      f.correct_with_orientation(truth, dt);
      if (aligned_at_0_499 && k == 498) *aligned_at_0_499 = f.aligned();
    }
    EXPECT_TRUE(f.aligned());
    return (f.gyro_bias() - bias).norm() / bias.norm();
  };
  he::EstimatorParams nominal;  // alignment_s = 0: aligned from the start
  he::EstimatorParams aligning;
  aligning.alignment_s = 0.5;
  aligning.alignment_gain_factor = 5.0;
  EXPECT_GT(unlearnt_after(nominal, 0.5, nullptr), 0.7);  // (1 + 2 t) e^(-2 t) = 0.74
  bool aligned_early = true;
  EXPECT_LT(unlearnt_after(aligning, 0.5, &aligned_early), 0.05);  // (1 + 10 t) e^(-10 t) = 0.04
  EXPECT_FALSE(aligned_early);
  EXPECT_LT(unlearnt_after(aligning, 2.0, nullptr), 0.01);
  // a re-initialised filter aligns again
  he::OrientationFilter f(aligning, g);
  f.initialise(truth, Eigen::Vector3d::Zero(), -g);
  for (int k = 0; k < 600; ++k) f.predict(bias, dt);
  ASSERT_TRUE(f.aligned());
  f.initialise(truth, Eigen::Vector3d::Zero(), -g);
  EXPECT_FALSE(f.aligned());
}

// The gravity correction aligns too (its low-pass stages unscaled): at 5x it
// still settles, and learns the tilt-rate bias within the first second.
TEST(OrientationFilter, GravityCorrectionKeepsItsGainsWhileAligningAndSettles) {
  he::EstimatorParams p;
  p.alignment_s = 0.5;
  p.alignment_gain_factor = 5.0;
  he::EstimatorParams nominal;
  const Eigen::Vector3d g = hyq_model().gravity();
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, -1, 0).normalized()));
  const Eigen::Vector3d accel = truth.conjugate() * (-g), bias(0.01, -0.02, 0.0), still = Eigen::Vector3d::Zero();
  auto run = [&](const he::EstimatorParams& params, int steps, double* tilt) {
    he::OrientationFilter f(params, g);
    f.initialise(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), accel);
    for (int k = 0; k < steps; ++k) {
      f.predict(bias, 0.001);
      f.correct_with_gravity(accel, &still, 0.001, true);
    }
    double yaw;
    tilt_yaw_error(f.orientation(), truth, *tilt, yaw);
    return (f.gyro_bias().head<2>() - bias.head<2>()).norm();
  };
  // (a faster gravity loop is under-damped with its reference's low-pass)
  double tilt_aligned, tilt_nominal;
  const double b_aligned = run(p, 1000, &tilt_aligned), b_nominal = run(nominal, 1000, &tilt_nominal);
  EXPECT_EQ(b_aligned, b_nominal);
  EXPECT_EQ(tilt_aligned, tilt_nominal);
  double tilt_end;
  EXPECT_LT(run(p, 20000, &tilt_end), 1e-4);
  EXPECT_LT(tilt_end, 1e-4);
}

TEST(OrientationFilter, GravityLevelsAStandingBaseAndLearnsTheTiltRateBias) {
  he::EstimatorParams p;
  const Eigen::Vector3d g = hyq_model().gravity();
  he::OrientationFilter f(p, g);
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, -1, 0).normalized()));
  const Eigen::Vector3d accel = truth.conjugate() * (-g), bias(0.01, -0.02, 0.0), still = Eigen::Vector3d::Zero();
  f.initialise(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), accel);  // 5.7 deg off
  for (int k = 0; k < 20000; ++k) {
    f.predict(bias, 0.001);
    EXPECT_TRUE(f.correct_with_gravity(accel, &still, 0.001, true));
  }
  double tilt, yaw;
  tilt_yaw_error(f.orientation(), truth, tilt, yaw);
  EXPECT_LT(tilt, 1e-4);
  EXPECT_LT((f.gyro_bias().head<2>() - bias.head<2>()).norm(), 1e-4);
}

TEST(OrientationFilter, NoStanceFootMeansNoGravityCorrection) {
  // Without the odometry velocity (no stance foot) the base acceleration is
  // unknown: the accelerometer is not taken as gravity.
  he::EstimatorParams p;
  const Eigen::Vector3d g = hyq_model().gravity();
  he::OrientationFilter f(p, g);
  const Eigen::Quaterniond start(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d accel = -g;  // a level base: the estimate is 0.1 rad off
  f.initialise(start, Eigen::Vector3d::Zero(), accel);
  for (int k = 0; k < 2000; ++k) {
    f.predict(Eigen::Vector3d::Zero(), 0.001);
    f.correct_with_gravity(accel, nullptr, 0.001, true);
  }
  EXPECT_LT(synth::angle_between(f.orientation(), start), 1e-9);
}

TEST(OrientationFilter, AccelerationCompensationKeepsTheTiltDuringSway) {
  // The base sways sideways (0.5 m/s^2 peak) without rotating; the
  // odometry velocity tells the filter, so the accelerometer's lateral part
  // is not mistaken for a tilt. Plain Mahony (no compensation) tilts.
  const Eigen::Vector3d g = hyq_model().gravity();
  double worst[2] = {0.0, 0.0};
  for (int compensate = 0; compensate < 2; ++compensate) {
    he::EstimatorParams p;
    if (!compensate) p.accel_compensation_time_constant_s = 0.0;
    he::OrientationFilter f(p, g);
    f.initialise(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), -g);
    const double w = 2.0 * M_PI * 0.5, A = 0.5 / (w * w);
    for (int k = 1; k < 10000; ++k) {
      const double t = k * 0.001;
      const Eigen::Vector3d a(0.0, A * w * w * std::sin(w * t), 0.0), v(0.0, -A * w * std::cos(w * t), 0.0);
      f.predict(Eigen::Vector3d::Zero(), 0.001);
      f.correct_with_gravity(a - g, &v, 0.001, true);
      if (t > 2.0)
        worst[compensate] =
            std::max(worst[compensate], synth::angle_between(f.orientation(), Eigen::Quaterniond::Identity()));
    }
  }
  EXPECT_LT(worst[1], 1e-3);  // < 0.06 deg
  EXPECT_GT(worst[0], 5.0 * worst[1]);
}

TEST(OrientationFilter, ARestartedGravityReferenceForgetsALandingsVelocityStep) {
  // A level base lands: the odometry velocity appears at 0 while the fall's
  // -0.3 m/s was never in it, and the specific force has no matching step.
  // Without a restart the low-pass holds that step and the filter tilts;
  // restarted at the landing it does not.
  const Eigen::Vector3d g = hyq_model().gravity(), still = Eigen::Vector3d::Zero();
  double tilt[2] = {0.0, 0.0};
  for (int restart = 0; restart < 2; ++restart) {
    he::EstimatorParams p;
    he::OrientationFilter f(p, g);
    f.initialise(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), -g);
    const Eigen::Vector3d falling(0.05, 0.0, -0.3);  // the odometry's last velocity before it stops
    for (int k = 0; k < 20; ++k) {
      f.predict(Eigen::Vector3d::Zero(), 0.001);
      f.correct_with_gravity(-g, &falling, 0.001, true);
    }
    if (restart) f.restart_gravity_reference(-g);
    for (int k = 0; k < 500; ++k) {
      f.predict(Eigen::Vector3d::Zero(), 0.001);
      f.correct_with_gravity(-g, &still, 0.001, true);
      tilt[restart] = std::max(tilt[restart], synth::angle_between(f.orientation(), Eigen::Quaterniond::Identity()));
    }
  }
  EXPECT_LT(tilt[1], 1e-9);
  EXPECT_GT(tilt[0], 1e-3);
}

TEST(OrientationFilter, TheGravityLoopLearnsNoBiasWhileTheBaseTurnsFast) {
  // The same tilt error, the base turning at 1 rad/s or at 0.1 rad/s: only
  // the slow turn teaches the bias integral.
  const Eigen::Vector3d g = hyq_model().gravity(), still = Eigen::Vector3d::Zero();
  const Eigen::Quaterniond start(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()));
  double learnt[2];
  for (int fast = 0; fast < 2; ++fast) {
    he::EstimatorParams p;
    he::OrientationFilter f(p, g);
    f.initialise(start, Eigen::Vector3d::Zero(), -g);
    const Eigen::Vector3d gyro(0.0, 0.0, fast ? 1.0 : 0.1);  // about the vertical: the tilt error stays
    for (int k = 0; k < 100; ++k) {
      f.predict(gyro, 0.001);
      f.correct_with_gravity(-g, &still, 0.001, true);
    }
    learnt[fast] = f.gyro_bias().norm();
  }
  EXPECT_EQ(learnt[1], 0.0);
  EXPECT_GT(learnt[0], 1e-5);
}

TEST(OrientationFilter, TheAlignmentTimeRunsOnlyWhileStanding) {
  he::EstimatorParams p;
  p.alignment_s = 0.5;
  const Eigen::Vector3d g = hyq_model().gravity();
  he::OrientationFilter f(p, g);
  f.initialise(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), -g);
  for (int k = 0; k < 1000; ++k) f.predict(Eigen::Vector3d::Zero(), 0.001, /*standing=*/false);  // 1 s in the air
  EXPECT_FALSE(f.aligned());
  for (int k = 0; k < 499; ++k) f.predict(Eigen::Vector3d::Zero(), 0.001, true);
  EXPECT_FALSE(f.aligned());
  f.predict(Eigen::Vector3d::Zero(), 0.001, true);
  EXPECT_TRUE(f.aligned());
}

TEST(OrientationFilter, FootholdsCorrectTheYaw) {
  he::EstimatorParams p;
  const Eigen::Vector3d g = hyq_model().gravity();
  he::OrientationFilter f(p, g);
  he::FeetVectors feet;
  feet[0] = {0.4, 0.3, -0.6};
  feet[1] = {0.4, -0.3, -0.6};
  feet[2] = {-0.4, 0.3, -0.6};
  feet[3] = {-0.4, -0.3, -0.6};
  const hm::StanceSet all{true, true, true, true};
  f.initialise(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), -g);
  // Settle the footholds, then a yaw-rate bias of 0.02 rad/s appears.
  for (int k = 0; k < 100; ++k) f.correct_yaw_with_footholds(feet, Eigen::Vector3d::Zero(), all, 0.001, true);
  for (int k = 0; k < 20000; ++k) {
    f.predict(Eigen::Vector3d(0, 0, 0.02), 0.001);
    f.correct_yaw_with_footholds(feet, Eigen::Vector3d::Zero(), all, 0.001, true);
  }
  EXPECT_LT(synth::angle_between(f.orientation(), Eigen::Quaterniond::Identity()), 1e-5);
  EXPECT_NEAR(f.gyro_bias().z(), 0.02, 1e-5);
  // Applied only when asked (with the IMU orientation the IMU has the yaw).
  const Eigen::Quaterniond before = f.orientation();
  f.predict(Eigen::Vector3d(0, 0, 0.02) + Eigen::Vector3d(0, 0, 0.5), 0.001);  // 0.5 mrad of yaw
  const Eigen::Quaterniond predicted = f.orientation();
  EXPECT_FALSE(f.correct_yaw_with_footholds(feet, Eigen::Vector3d::Zero(), all, 0.001, false));
  EXPECT_TRUE(f.orientation().coeffs() == predicted.coeffs());
  EXPECT_GT(synth::angle_between(before, predicted), 4e-4);
}

// ---------------------------------------------------------------- position filter

TEST(LegOdometryFilter, IntegratesTheAccelerometerExactly) {
  he::EstimatorParams p;
  const Eigen::Vector3d g = hyq_model().gravity();
  he::LegOdometryFilter kf(p, g);
  std::array<Eigen::Vector3d, hm::kNumLegs> feet{};
  for (auto& f : feet) f.setZero();
  kf.initialise(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0), feet);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d a_world(0.2, -0.1, 0.05);
  const Eigen::Vector3d f = R.transpose() * (a_world - g);
  for (int k = 0; k < 1000; ++k) kf.predict(R, f, {false, false, false, false}, 0.001);
  EXPECT_LT((kf.position() - (Eigen::Vector3d(1, 2, 3) + Eigen::Vector3d(0.1, 0, 0) + 0.5 * a_world)).norm(), 1e-12);
  EXPECT_LT((kf.velocity() - (Eigen::Vector3d(0.1, 0, 0) + a_world)).norm(), 1e-12);
}

TEST(LegOdometryFilter, CovarianceStaysConsistent) {
  // Random predicts, touch-downs and updates: P symmetric positive
  // semi-definite, the relative-position variance equals H P H^T by hand,
  // the foot anchor has the covariance of p + r.
  he::EstimatorParams p;
  he::LegOdometryFilter kf(p, hyq_model().gravity());
  std::mt19937 rng(4);
  std::array<Eigen::Vector3d, hm::kNumLegs> feet;
  for (int i = 0; i < hm::kNumLegs; ++i) feet[i] = random_vector(rng, 0.5);
  kf.initialise(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), feet);
  std::bernoulli_distribution coin(0.9);
  for (int k = 0; k < 2000; ++k) {
    const hm::StanceSet stance{coin(rng), coin(rng), coin(rng), coin(rng)};
    const Eigen::Matrix3d R = he::quaternion_from_rotation_vector(random_vector(rng, 0.2)).toRotationMatrix();
    kf.predict(R, Eigen::Vector3d(0, 0, 9.81) + random_vector(rng, 0.5), stance, 0.001);
    for (int i = 0; i < hm::kNumLegs; ++i) {
      if (!stance[i]) continue;
      if (k % 97 == i) {
        kf.anchor_foot(i, random_vector(rng, 0.5));
        const int f = he::LegOdometryFilter::foot_index(i);
        const auto& P = kf.covariance();
        EXPECT_LT(
            (P.block<3, 3>(f, f) - P.block<3, 3>(0, 0) - std::pow(p.kinematics_noise, 2) * Eigen::Matrix3d::Identity())
                .norm(),
            1e-15);
        EXPECT_LT((P.block<3, 3>(f, 3) - P.block<3, 3>(0, 3)).norm(), 1e-15);
      } else {
        kf.update_foot_position(i, kf.foot(i) - kf.position() + random_vector(rng, 0.003));
      }
      kf.update_velocity(kf.velocity() + random_vector(rng, 0.02));
    }
    kf.symmetrize();
  }
  const auto& P = kf.covariance();
  EXPECT_TRUE(P == P.transpose());
  Eigen::SelfAdjointEigenSolver<he::LegOdometryFilter::Covariance> es(P);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-12);
  const hm::StanceSet use{true, false, true, true};
  Eigen::Matrix<double, 3, he::LegOdometryFilter::kStateSize> H = Eigen::Matrix<double, 3, 21>::Zero();
  H.leftCols<3>().setIdentity();
  for (int i : {0, 2, 3}) H.block<3, 3>(0, he::LegOdometryFilter::foot_index(i)) = -Eigen::Matrix3d::Identity() / 3.0;
  EXPECT_NEAR(kf.relative_position_variance_trace(use), (H * P * H.transpose()).trace(), 1e-15);
  EXPECT_TRUE(std::isinf(kf.relative_position_variance_trace({false, false, false, false})));
}

TEST(LegOdometryFilter, PredictIsFPFtPlusQ) {
  // The block-wise propagation equals the dense F P F^T + Q (Bloesch 2013
  // eq. 27-31 linearised with R given).
  he::EstimatorParams p;
  he::LegOdometryFilter kf(p, hyq_model().gravity());
  std::mt19937 rng(5);
  std::array<Eigen::Vector3d, hm::kNumLegs> feet;
  for (int i = 0; i < hm::kNumLegs; ++i) feet[i] = random_vector(rng, 0.5);
  kf.initialise(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), feet);
  for (int k = 0; k < 50; ++k) {  // some correlations
    kf.predict(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 9.81), {true, true, true, true}, 0.01);
    for (int i = 0; i < hm::kNumLegs; ++i) kf.update_foot_position(i, random_vector(rng, 0.5));
    kf.update_velocity(random_vector(rng, 0.1));
  }
  const he::LegOdometryFilter::Covariance P0 = kf.covariance();
  const Eigen::Matrix3d R = he::quaternion_from_rotation_vector(Eigen::Vector3d(0.1, -0.2, 0.3)).toRotationMatrix();
  const double dt = 0.004;
  const hm::StanceSet stance{true, false, true, true};
  kf.predict(R, Eigen::Vector3d(0.3, -0.2, 9.5), stance, dt);
  using Cov = he::LegOdometryFilter::Covariance;
  Cov F = Cov::Identity(), Q = Cov::Zero();
  F.block<3, 3>(0, 3) = dt * Eigen::Matrix3d::Identity();
  F.block<3, 3>(0, 6) = -0.5 * dt * dt * R;
  F.block<3, 3>(3, 6) = -dt * R;
  const double qa = p.accel_noise * p.accel_noise;
  Q.block<3, 3>(0, 0) = qa * dt * dt * dt / 3.0 * Eigen::Matrix3d::Identity();
  Q.block<3, 3>(0, 3) = Q.block<3, 3>(3, 0) = qa * dt * dt / 2.0 * Eigen::Matrix3d::Identity();
  Q.block<3, 3>(3, 3) = qa * dt * Eigen::Matrix3d::Identity();
  Q.block<3, 3>(6, 6) = std::pow(p.accel_bias_noise, 2) * dt * Eigen::Matrix3d::Identity();
  for (int i = 0; i < hm::kNumLegs; ++i)
    Q.block<3, 3>(9 + 3 * i, 9 + 3 * i) =
        std::pow(stance[i] ? p.foot_drift_noise : p.swing_foot_noise, 2) * dt * Eigen::Matrix3d::Identity();
  const Cov expected = F * P0 * F.transpose() + Q;
  EXPECT_LT((kf.covariance() - expected).cwiseAbs().maxCoeff(), 1e-15 + 1e-12 * expected.cwiseAbs().maxCoeff());
}

TEST(LegOdometryFilter, StanceFeetHoldThePosition) {
  // The base stands still; the accelerometer has a bias the filter does not
  // know: the kinematics and the odometry hold p, and b_a is learnt.
  he::EstimatorParams p;
  const Eigen::Vector3d g = hyq_model().gravity();
  he::LegOdometryFilter kf(p, g);
  std::array<Eigen::Vector3d, hm::kNumLegs> feet = {Eigen::Vector3d(0.4, 0.3, 0), Eigen::Vector3d(0.4, -0.3, 0),
                                                    Eigen::Vector3d(-0.4, 0.3, 0), Eigen::Vector3d(-0.4, -0.3, 0)};
  const Eigen::Vector3d base(0, 0, 0.6), bias(0.05, -0.05, 0.1);
  kf.initialise(base, Eigen::Vector3d::Zero(), feet);
  const hm::StanceSet all{true, true, true, true};
  for (int k = 0; k < 10000; ++k) {
    kf.predict(Eigen::Matrix3d::Identity(), -g + bias, all, 0.001);
    for (int i = 0; i < hm::kNumLegs; ++i) {
      kf.update_foot_position(i, feet[i] - base);
      kf.update_velocity(Eigen::Vector3d::Zero());
    }
    kf.symmetrize();
  }
  EXPECT_LT((kf.position() - base).norm(), 2e-3);
  EXPECT_LT((kf.accel_bias() - bias).norm(), 1e-3);
  EXPECT_LT(kf.velocity().norm(), 1e-4);
}

}  // namespace
