// Mahony explicit complementary filter with gyro bias (see orientation_filter.hpp).
#include "hyq/estimator/orientation_filter.hpp"

#include <algorithm>
#include <cmath>

namespace hyq::estimator {

Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q_in) {
  // q and -q are the same rotation: take w >= 0 for the angle in [0, pi].
  const Eigen::Quaterniond q = q_in.w() < 0.0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * w.x(), s * w.y(), s * w.z());
}

Eigen::Quaterniond orientation_from_gravity(const Eigen::Vector3d& f) {
  // At rest f = R^T (0, 0, g): for R = Ry(pitch) Rx(roll),
  // f ~ (-sin p, sin r cos p, cos r cos p).
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  return Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

void OrientationFilter::initialise(const Eigen::Quaterniond& orientation, const Eigen::Vector3d& gyro_bias,
                                   const Eigen::Vector3d& specific_force_body) {
  orientation_ = orientation.normalized();
  bias_ = gyro_bias;
  elapsed_s_ = 0.0;
  clamp_bias();
  force_lpf1_ = force_lpf2_ = orientation_ * specific_force_body;
  accel_lpf1_.setZero();
  accel_lpf2_.setZero();
  reference_velocity_.setZero();
  have_reference_velocity_ = false;
  held_.fill(false);
  settled_.fill(false);
  settle_samples_.fill(0);
  settle_time_.fill(0.0);
  for (Eigen::Vector3d& f : footholds_) f.setZero();
  estimate_rate_.setZero();
}

void OrientationFilter::predict(const Eigen::Vector3d& gyro, double dt, bool standing) {
  estimate_rate_ = gyro - bias_;
  if (standing) elapsed_s_ += dt;
  orientation_ = (orientation_ * quaternion_from_rotation_vector(estimate_rate_ * dt)).normalized();
}

void OrientationFilter::apply_correction(const Eigen::Vector3d& error_body, double kp, double ki, double dt, bool align,
                                         bool learn_only_slow) {
  if (align && !aligned()) {
    // Alignment: s^2 + kp s + ki with its roots scaled by f (kp f, ki f^2):
    // f times faster, the same damping (the gravity loop's low-pass aside).
    const double f = params_->alignment_gain_factor;
    kp *= f;
    ki *= f * f;
  }
  // Mahony 2008 eq. 32: the correction kp * w_mes adds to the angular
  // velocity (body frame), the bias integrates -ki * w_mes.
  orientation_ = (orientation_ * quaternion_from_rotation_vector(kp * dt * error_body)).normalized();
  const double max_rate = params_->bias_learning_max_rate;
  if (!learn_only_slow || max_rate <= 0.0 || estimate_rate_.norm() <= max_rate) bias_ -= ki * dt * error_body;
  estimate_rate_ += kp * error_body;
  clamp_bias();
}

void OrientationFilter::clamp_bias() {
  const double m = params_->max_gyro_bias;
  bias_ = bias_.cwiseMax(-m).cwiseMin(m);
}

void OrientationFilter::correct_with_orientation(const Eigen::Quaterniond& measured, double dt) {
  // w_mes = rotation vector of R_hat^T R_y (Mahony eq. 13, passive form).
  const Eigen::Vector3d error = rotation_vector(orientation_.conjugate() * measured.normalized());
  apply_correction(error, params_->imu_orientation_kp, params_->imu_orientation_ki, dt);
}

void OrientationFilter::restart_gravity_reference(const Eigen::Vector3d& specific_force_body) {
  force_lpf1_ = force_lpf2_ = orientation_ * specific_force_body;
  accel_lpf1_ = accel_lpf2_ = force_lpf2_ + gravity_;
  have_reference_velocity_ = false;
}

bool OrientationFilter::correct_with_gravity(const Eigen::Vector3d& specific_force_body,
                                             const Eigen::Vector3d* odometry_velocity_world, double dt, bool apply) {
  // The accelerometer measures f = R^T (a - g). With the base acceleration a
  // known (derivative of the leg-odometry velocity), f_world - a = -g is the
  // pure "up" direction; both terms go through the same low-pass so that
  // its lag does not appear as a tilt.
  const Eigen::Vector3d force_world = orientation_ * specific_force_body;
  // Base acceleration from the odometry velocity; without one (no stance
  // foot), or on the first sample after such a gap, the accelerometer's own
  // a = R f + g, i.e. no information.
  const Eigen::Vector3d inertial_accel = force_world + gravity_;
  Eigen::Vector3d accel = inertial_accel;
  if (odometry_velocity_world) {
    if (have_reference_velocity_) accel = (*odometry_velocity_world - reference_velocity_) / dt;
    reference_velocity_ = *odometry_velocity_world;
    have_reference_velocity_ = true;
  } else {
    have_reference_velocity_ = false;
  }

  const double tau = params_->accel_compensation_time_constant_s;
  if (tau > 0.0) {
    const double alpha = dt / (tau + dt);
    force_lpf1_ += alpha * (force_world - force_lpf1_);
    force_lpf2_ += alpha * (force_lpf1_ - force_lpf2_);
    accel_lpf1_ += alpha * (accel - accel_lpf1_);
    accel_lpf2_ += alpha * (accel_lpf1_ - accel_lpf2_);
    if (!odometry_velocity_world) {
      // Keep the difference of the two filters at exactly -g (no
      // information), so that the odometry's return starts from there.
      accel_lpf1_ = force_lpf1_ + gravity_;
      accel_lpf2_ = force_lpf2_ + gravity_;
    }
  } else {
    force_lpf1_ = force_lpf2_ = force_world;
    accel_lpf1_.setZero();
    accel_lpf2_.setZero();
    if (!odometry_velocity_world) accel_lpf1_ = accel_lpf2_ = inertial_accel;
  }
  if (!apply) return false;

  const Eigen::Vector3d up_measured = force_lpf2_ - accel_lpf2_;
  const double g = gravity_.norm();
  const double norm = up_measured.norm();
  if (!(std::abs(norm - g) <= params_->gravity_tolerance * g) || norm <= 0.0) return false;
  // v x v_hat in the body frame = R^T (R v x e_up) for v_hat = R^T e_up.
  const Eigen::Vector3d up_reference = -gravity_ / g;
  const Eigen::Vector3d error_world = (up_measured / norm).cross(up_reference);
  // Nominal gains even while aligning: with the reference's low-pass in the
  // loop, five times the gains leave it under-damped, and the encoders'
  // differenced rates in the odometry acceleration then tilt it by degrees.
  apply_correction(orientation_.conjugate() * error_world, params_->orientation_kp, params_->orientation_ki, dt,
                   /*align=*/false, /*learn_only_slow=*/true);
  return true;
}

bool OrientationFilter::correct_yaw_with_footholds(const FeetVectors& feet_base,
                                                   const Eigen::Vector3d& base_position_world,
                                                   const model::StanceSet& stance, double dt, bool apply,
                                                   const FeetVectors* foot_velocity_world) {
  // 1. The settled footholds (a foot that left stance is released; a held
  //    one moves with its known velocity, the running mean of a settling one
  //    as a whole).
  int n = 0;
  Eigen::Vector3d mean_base = Eigen::Vector3d::Zero(), mean_world = Eigen::Vector3d::Zero();
  for (int i = 0; i < model::kNumLegs; ++i) {
    if (!stance[i]) held_[i] = settled_[i] = false;
    if (held_[i] && foot_velocity_world) footholds_[i] += dt * (*foot_velocity_world)[i];
    if (!settled_[i]) continue;
    ++n;
    mean_base += feet_base[i];
    mean_world += footholds_[i];
  }
  // 2. Their yaw error. Mahony's vector measurements with the centred foot
  //    vectors: v_i = c_i^B (measured), v_hat_i = R^T c_i^W (footholds).
  //    For a small error R_hat = R exp(d), sum v_i x v_hat_i = -M d with
  //    M = sum |c|^2 I - c c^T; normalised by sum |c|^2 (~ M's yaw entry for
  //    horizontal feet) it is -d_yaw, so the yaw rate of the correction is ~kp.
  const Eigen::Matrix3d Rt = orientation_.conjugate().toRotationMatrix();
  const Eigen::Vector3d up = -gravity_.normalized();
  Eigen::Vector3d yaw_error_body = Eigen::Vector3d::Zero();
  bool have_error = false;
  if (n >= 2) {
    mean_base /= n;
    mean_world /= n;
    Eigen::Vector3d error = Eigen::Vector3d::Zero();
    double spread = 0.0;
    for (int i = 0; i < model::kNumLegs; ++i) {
      if (!settled_[i]) continue;
      const Eigen::Vector3d cb = feet_base[i] - mean_base;
      error += cb.cross(Rt * (footholds_[i] - mean_world));
      spread += cb.squaredNorm();
    }
    if (spread > 1e-4) {
      // Yaw only: the tilt has the gravity reference.
      const Eigen::Vector3d error_world = orientation_ * (error / spread);
      yaw_error_body = Rt * (up * up.dot(error_world));
      have_error = true;
    }
  }
  // 3. New footholds continue the chain of the settled ones: each is placed
  //    with the pose those imply (the orientation without their yaw error,
  //    the base position from their kinematics) rather than with the
  //    estimate's current errors, and averaged over foothold_settle_time_s
  //    before it counts (one sample's kinematic noise would otherwise add up
  //    over the steps). With nothing settled, the feet settle at once on the
  //    estimate (start-up, or after all feet were lifted).
  const Eigen::Quaterniond reference_orientation =
      have_error ? Eigen::Quaterniond(orientation_ * quaternion_from_rotation_vector(yaw_error_body)) : orientation_;
  Eigen::Vector3d reference_position = base_position_world;
  if (n > 0) {
    reference_position.setZero();
    for (int i = 0; i < model::kNumLegs; ++i)
      if (settled_[i]) reference_position += footholds_[i] - reference_orientation * feet_base[i];
    reference_position /= n;
  }
  for (int i = 0; i < model::kNumLegs; ++i) {
    if (!stance[i] || settled_[i]) continue;
    const Eigen::Vector3d foothold = reference_position + reference_orientation * feet_base[i];
    if (!held_[i]) {
      held_[i] = true;
      footholds_[i] = foothold;
      settle_samples_[i] = 1;
      settle_time_[i] = 0.0;
    } else {
      ++settle_samples_[i];
      footholds_[i] += (foothold - footholds_[i]) / settle_samples_[i];
      settle_time_[i] += dt;
    }
    if (n == 0 || settle_time_[i] >= params_->foothold_settle_time_s) settled_[i] = true;
  }
  if (!have_error || !apply) return false;
  apply_correction(yaw_error_body, params_->foothold_yaw_kp, params_->foothold_yaw_ki, dt, /*align=*/true,
                   /*learn_only_slow=*/true);
  return true;
}

}  // namespace hyq::estimator
