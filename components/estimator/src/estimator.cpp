// The state estimator: orientation filter, contact detection, position filter
// and the model-derived outputs (see estimator.hpp).
#include "hyq/estimator/estimator.hpp"

#include <cmath>
#include <stdexcept>

#include "hyq/model/dynamics.hpp"
#include "hyq/model/kinematics.hpp"

namespace hyq::estimator {

namespace {

template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

bool positive(double x) { return x > 0.0 && std::isfinite(x); }
bool non_negative(double x) { return x >= 0.0 && std::isfinite(x); }

}  // namespace

const char* validate_params(const EstimatorParams& p) {
  if (!positive(p.max_dt_s)) return "max_dt_s must be > 0";
  if (!positive(p.quaternion_norm_tolerance)) return "quaternion_norm_tolerance must be > 0";
  if (!positive(p.imu_orientation_kp)) return "imu_orientation_kp must be > 0";
  if (!non_negative(p.imu_orientation_ki)) return "imu_orientation_ki must be >= 0";
  if (!non_negative(p.orientation_kp)) return "orientation_kp must be >= 0";
  if (!non_negative(p.orientation_ki)) return "orientation_ki must be >= 0";
  if (!positive(p.gravity_tolerance)) return "gravity_tolerance must be > 0";
  if (!non_negative(p.gravity_settle_s)) return "gravity_settle_s must be >= 0";
  if (!std::isfinite(p.accel_compensation_time_constant_s)) return "accel_compensation_time_constant_s must be finite";
  if (!non_negative(p.foothold_yaw_kp)) return "foothold_yaw_kp must be >= 0";
  if (!non_negative(p.foothold_yaw_ki)) return "foothold_yaw_ki must be >= 0";
  if (!non_negative(p.foothold_settle_time_s)) return "foothold_settle_time_s must be >= 0";
  if (!p.initial_gyro_bias.allFinite()) return "initial_gyro_bias must be finite";
  if (!positive(p.max_gyro_bias)) return "max_gyro_bias must be > 0";
  if (!non_negative(p.accel_noise)) return "accel_noise must be >= 0";
  if (!non_negative(p.accel_bias_noise)) return "accel_bias_noise must be >= 0";
  if (!non_negative(p.foot_drift_noise)) return "foot_drift_noise must be >= 0";
  if (!positive(p.swing_foot_noise)) return "swing_foot_noise must be > 0";
  if (!positive(p.kinematics_noise)) return "kinematics_noise must be > 0";
  if (!positive(p.odometry_velocity_noise)) return "odometry_velocity_noise must be > 0";
  if (!positive(p.initial_position_std)) return "initial_position_std must be > 0";
  if (!positive(p.initial_velocity_std)) return "initial_velocity_std must be > 0";
  if (!positive(p.initial_accel_bias_std)) return "initial_accel_bias_std must be > 0";
  if (!std::isfinite(p.contact_force_on_n) || !std::isfinite(p.contact_force_off_n))
    return "contact_force_on_n and contact_force_off_n must be finite";
  if (!(p.contact_force_off_n < p.contact_force_on_n)) return "contact_force_off_n must be < contact_force_on_n";
  if (!positive(p.leg_jacobian_damping)) return "leg_jacobian_damping must be > 0";
  if (!non_negative(p.foot_radius)) return "foot_radius must be >= 0";
  if (!p.initial_position_xy.allFinite()) return "initial_position_xy must be finite";
  if (!non_negative(p.alignment_s)) return "alignment_s must be >= 0";
  if (!(p.alignment_gain_factor >= 1.0) || !std::isfinite(p.alignment_gain_factor))
    return "alignment_gain_factor must be >= 1";
  if (!non_negative(p.converge_time_s)) return "converge_time_s must be >= 0";
  if (!positive(p.converge_position_var)) return "converge_position_var must be > 0";
  if (!positive(p.converge_velocity_var)) return "converge_velocity_var must be > 0";
  if (const char* problem = validate_com_offset_params(p.com_offset); *problem) return problem;
  return "";
}

const char* to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::None:
      return "none";
    case RejectReason::NonFinite:
      return "NaN or Inf in the input";
    case RejectReason::NonPositiveDt:
      return "stamp not after the previous one";
    case RejectReason::DtTooLarge:
      return "gap since the previous sample above max_dt_s";
    case RejectReason::BadQuaternion:
      return "IMU orientation is not a unit quaternion";
  }
  return "?";
}

namespace {
const EstimatorParams& checked(const model::Model& model, const EstimatorParams& p) {
  const char* problem = validate_params(p);
  if (*problem) throw std::invalid_argument(std::string("estimator params: ") + problem);
  // The tilt reference and the initial height need a gravity direction.
  if (!(model.gravity().norm() > 1e-3)) throw std::invalid_argument("estimator: the model has no gravity");
  return p;
}
}  // namespace

Estimator::Estimator(const model::Model& model, const EstimatorParams& params)
    : model_(model),
      params_(checked(model, params)),
      data_(model),
      orientation_(params_, model.gravity()),
      position_(params_, model.gravity()),
      contacts_(params_.contact_force_on_n, params_.contact_force_off_n),
      com_offset_(params_.com_offset) {
  q_fk_.setZero();
  v_fk_.setZero();
  zero_accel_.setZero();
  R_fk_.setIdentity();
  p_fk_.setZero();
  for (int i = 0; i < model::kNumLegs; ++i) {
    foot_base_[i].setZero();
    foot_rel_vel_base_[i].setZero();
    foot_force_base_[i].setZero();
    shank_rel_omega_base_[i].setZero();
    foot_roll_vel_world_[i].setZero();
    normal_force_[i] = 0.0;
  }
  reset();
}

void Estimator::reset() {
  initialised_ = false;
  last_stamp_ns_ = 0;
  stance_time_s_ = 0.0;
  since_contact_change_s_ = 0.0;
  last_reject_ = RejectReason::None;
  contacts_.reset();
  com_offset_.reset();
  out_ = EstimatorOutput{};
  for (int i = 0; i < model::kNumLegs; ++i) {
    out_.feet_position_world[i].setZero();
    out_.feet_position_base[i].setZero();
    out_.foot_force_world[i].setZero();
  }
}

BaseImu imu_at_base(const EstimatorInput& in, const Eigen::Vector3d* previous_gyro_base, double dt) {
  const Eigen::Quaterniond mount = in.imu_mount_orientation.normalized();
  BaseImu b;
  b.gyro = mount * in.gyro;
  const Eigen::Vector3d& r = in.imu_mount_position;
  b.accel = mount * in.accel - b.gyro.cross(b.gyro.cross(r));
  if (previous_gyro_base && dt > 0.0) b.accel -= ((b.gyro - *previous_gyro_base) / dt).cross(r);
  b.orientation = in.imu_orientation.normalized() * mount.conjugate();
  return b;
}

RejectReason Estimator::validate(const EstimatorInput& in, double& dt) const {
  if (!all_finite(in.q) || !all_finite(in.qd) || !all_finite(in.tau) || !all_finite(in.gyro) || !all_finite(in.accel) ||
      !all_finite(in.imu_orientation.coeffs()) || !all_finite(in.imu_mount_position) ||
      !all_finite(in.imu_mount_orientation.coeffs()))
    return RejectReason::NonFinite;
  if (!(std::abs(in.imu_mount_orientation.norm() - 1.0) <= params_.quaternion_norm_tolerance))
    return RejectReason::BadQuaternion;
  if (imu_orientation_used(in) && !(std::abs(in.imu_orientation.norm() - 1.0) <= params_.quaternion_norm_tolerance))
    return RejectReason::BadQuaternion;
  if (initialised_) {
    if (in.stamp_ns <= last_stamp_ns_) return RejectReason::NonPositiveDt;
    dt = 1e-9 * static_cast<double>(in.stamp_ns - last_stamp_ns_);
    if (dt > params_.max_dt_s) return RejectReason::DtTooLarge;
  }
  return RejectReason::None;
}

void Estimator::compute_kinematics_and_forces(const EstimatorInput& in, const Eigen::Vector3d& position,
                                              const Eigen::Matrix3d& R, const Eigen::Vector3d& linear_velocity_world,
                                              const Eigen::Vector3d& angular_velocity_body) {
  const Eigen::Quaterniond quat(R);
  q_fk_.head<3>() = position;
  q_fk_.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
  q_fk_.tail<model::kNumJoints>() = in.q;
  v_fk_.head<3>().noalias() = R.transpose() * linear_velocity_world;
  v_fk_.segment<3>(3) = angular_velocity_body;
  v_fk_.tail<model::kNumJoints>() = in.qd;

  // One placement pass for everything: feet, their Jacobians, the CoM and
  // the bias torques h = C(q, v) v + g(q) (RNEA with qdd = 0).
  model::forward_kinematics(model_, data_, q_fk_);
  model::foot_jacobians_from_kinematics(model_, data_, false);
  model::center_of_mass_from_kinematics(model_, data_, false);
  model::rnea_from_kinematics(model_, data_, v_fk_, zero_accel_, data_.nle);
  R_fk_ = data_.oMi[0].R;
  p_fk_ = data_.oMi[0].p;

  const Eigen::Vector3d up = -model_.gravity().normalized();
  for (int i = 0; i < model::kNumLegs; ++i) {
    const int col = model::v_index_of_joint(model::kJointsPerLeg * i);
    const Eigen::Matrix3d J = data_.J_foot_base[i].middleCols<3>(col);
    foot_base_[i] = data_.foot_pos_base[i];
    foot_rel_vel_base_[i].noalias() = J * in.qd.segment<3>(model::kJointsPerLeg * i);
    Eigen::Vector3d tau_leg = in.tau.segment<3>(model::kJointsPerLeg * i);
    if (params_.subtract_joint_damping)
      tau_leg -= model_.damping()
                     .segment<3>(model::kJointsPerLeg * i)
                     .cwiseProduct(in.qd.segment<3>(model::kJointsPerLeg * i));
    foot_force_base_[i] = estimate_foot_force(J, tau_leg, data_.nle.segment<3>(col), params_.leg_jacobian_damping);
    normal_force_[i] = up.dot(R_fk_ * foot_force_base_[i]);
    // Angular velocity of the lower leg (the foot sphere is fixed to it)
    // relative to the base: the joint axes (world) times their rates, along
    // the chain from the foot body to the base.
    if (rolling_compensated()) {
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      for (int b = model_.foot_body(static_cast<model::Leg>(i)); b > 0; b = model_.body(b).parent) {
        const model::Model::Body& body = model_.body(b);
        w.noalias() += data_.oMi[static_cast<size_t>(b)].R * (body.axis * in.qd[body.joint]);
      }
      shank_rel_omega_base_[i].noalias() = R_fk_.transpose() * w;
    }
  }
  // CoM in the base frame, and its velocity due to the joints alone (the
  // joint columns of J_com give R * that), so that the CoM can be moved to the
  // final pose and twist of the step without another kinematics pass.
  com_base_.noalias() = R_fk_.transpose() * (data_.com - p_fk_);
  com_rel_vel_base_.noalias() = R_fk_.transpose() * (data_.J_com.rightCols<model::kNumJoints>() * in.qd);
}

void Estimator::compute_rolling_velocities(const Eigen::Matrix3d& R, const Eigen::Vector3d& omega_body) {
  // Rolling without slipping on the ground (normal e_up): the material point
  // of the sphere at the contact is at rest, so the centre, r e_up above it,
  // moves with omega_shank x (r e_up), omega_shank = R (omega + omega_rel).
  if (!rolling_compensated()) {
    for (Eigen::Vector3d& u : foot_roll_vel_world_) u.setZero();
    return;
  }
  const Eigen::Vector3d r_up = -params_.foot_radius * model_.gravity().normalized();
  for (int i = 0; i < model::kNumLegs; ++i)
    foot_roll_vel_world_[i] = (R * (omega_body + shank_rel_omega_base_[i])).cross(r_up);
}

void Estimator::initialise(const EstimatorInput& in) {
  // Orientation: the IMU's, or roll/pitch from gravity with yaw 0.
  const Eigen::Quaterniond q0 = imu_orientation_used(in) ? imu_.orientation : orientation_from_gravity(imu_.accel);
  orientation_.initialise(q0, params_.initial_gyro_bias, imu_.accel);
  const Eigen::Matrix3d R0 = q0.toRotationMatrix();
  const Eigen::Vector3d omega = orientation_.angular_velocity(imu_.gyro);
  const Eigen::Vector3d xy0(params_.initial_position_xy.x(), params_.initial_position_xy.y(), 0.0);
  compute_kinematics_and_forces(in, xy0, R0, Eigen::Vector3d::Zero(), omega);
  contacts_.initialise(normal_force_);

  // Height: the ground (foot centre - radius, along the vertical) of the feet
  // in contact, or of all feet when none is, is at z = 0.
  const model::StanceSet& contact = contacts_.contact();
  int n = 0;
  for (bool c : contact) n += c ? 1 : 0;
  double z = 0.0;
  for (int i = 0; i < model::kNumLegs; ++i)
    if (contact[i] || n == 0) z += params_.foot_radius - (R0 * foot_base_[i]).z();
  z /= (n == 0 ? model::kNumLegs : n);
  const Eigen::Vector3d p0(xy0.x(), xy0.y(), z);
  std::array<Eigen::Vector3d, model::kNumLegs> feet;
  for (int i = 0; i < model::kNumLegs; ++i) feet[i] = p0 + R0 * foot_base_[i];
  position_.initialise(p0, Eigen::Vector3d::Zero(), feet);

  stance_time_s_ = 0.0;
  since_contact_change_s_ = 0.0;
  last_stamp_ns_ = in.stamp_ns;
  initialised_ = true;
  fill_output(in, omega, 0.0);
}

StepVerdict Estimator::step(const EstimatorInput& in) {
  double dt = 0.0;
  const RejectReason reason = validate(in, dt);
  last_reject_ = reason;
  if (reason != RejectReason::None) return StepVerdict::Rejected;
  imu_ = imu_at_base(in, initialised_ ? &previous_gyro_base_ : nullptr, dt);
  previous_gyro_base_ = imu_.gyro;
  if (!initialised_) {
    initialise(in);
    return StepVerdict::Ok;
  }
  const bool use_imu = imu_orientation_used(in);
  const bool copy_imu = use_imu && params_.copy_imu_orientation;
  const auto used_rotation = [&]() -> Eigen::Matrix3d {
    return copy_imu ? imu_.orientation.toRotationMatrix() : orientation_.rotation();
  };

  // 1. Gyro integration, then the model at the predicted pose: foot forces
  //    and contacts (bias torques need the orientation for gravity).
  int n_previous = 0;
  for (int i = 0; i < model::kNumLegs; ++i) n_previous += contacts_.contact()[i];
  orientation_.predict(imu_.gyro, dt, n_previous >= 3);
  const Eigen::Vector3d omega_predicted = orientation_.angular_velocity(imu_.gyro);
  const Eigen::Matrix3d R_predicted = used_rotation();
  compute_kinematics_and_forces(in, position_.position(), R_predicted, position_.velocity(), omega_predicted);
  const model::StanceSet previous = contacts_.contact();
  const model::StanceSet contact = contacts_.update(normal_force_);

  // 2. Orientation corrections.
  compute_rolling_velocities(R_predicted, omega_predicted);
  int n_stance = 0;
  Eigen::Vector3d odometry_velocity = Eigen::Vector3d::Zero();
  for (int i = 0; i < model::kNumLegs; ++i) {
    if (!contact[i]) continue;
    ++n_stance;
    odometry_velocity +=
        foot_roll_vel_world_[i] - R_predicted * (foot_rel_vel_base_[i] + omega_predicted.cross(foot_base_[i]));
  }
  if (n_stance > 0) odometry_velocity /= n_stance;
  since_contact_change_s_ = contact == previous ? since_contact_change_s_ + dt : 0.0;
  if (contact != previous && params_.gravity_settle_s > 0.0) orientation_.restart_gravity_reference(imu_.accel);
  const bool gravity_settled = since_contact_change_s_ >= params_.gravity_settle_s - 1e-9;  // 1e-9: a sum of dt
  orientation_.correct_with_gravity(imu_.accel, n_stance > 0 ? &odometry_velocity : nullptr, dt,
                                    !use_imu && gravity_settled);
  if (use_imu) orientation_.correct_with_orientation(imu_.orientation, dt);
  orientation_.correct_yaw_with_footholds(foot_base_, position_.position(), contact, dt, !use_imu,
                                          rolling_compensated() ? &foot_roll_vel_world_ : nullptr);
  const Eigen::Matrix3d R = used_rotation();
  const Eigen::Vector3d omega = orientation_.angular_velocity(imu_.gyro);
  // The rate of the estimated orientation (not gyro - bias alone: while the
  // bias converges their difference would move the footholds with the base).
  const Eigen::Vector3d omega_odometry = copy_imu ? omega : Eigen::Vector3d(orientation_.estimate_rate());

  // 3. Position filter: IMU prediction (with the rolling of the stance foot
  //    centres), touch-down anchoring, stance updates. The rolling velocity
  //    uses the same orientation and rate as the leg odometry.
  compute_rolling_velocities(R, omega_odometry);
  position_.predict(R, imu_.accel, contact, dt, rolling_compensated() ? &foot_roll_vel_world_ : nullptr);
  for (int i = 0; i < model::kNumLegs; ++i) {
    if (!contact[i]) continue;
    const Eigen::Vector3d relative = R * foot_base_[i];
    if (!previous[i]) {
      position_.anchor_foot(i, relative);  // the anchor is this sample's kinematic measurement
    } else {
      position_.update_foot_position(i, relative);
    }
    // Foot centre velocity v + R (w x p^B + J qd) = its rolling velocity.
    position_.update_velocity(foot_roll_vel_world_[i] -
                              R * (foot_rel_vel_base_[i] + omega_odometry.cross(foot_base_[i])));
  }
  position_.symmetrize();

  if (n_stance >= 2) stance_time_s_ += dt;
  last_stamp_ns_ = in.stamp_ns;
  fill_output(in, omega, dt);
  return StepVerdict::Ok;
}

void Estimator::fill_output(const EstimatorInput& in, const Eigen::Vector3d& omega, double dt) {
  const bool copy_imu = imu_orientation_used(in) && params_.copy_imu_orientation;
  const Eigen::Quaterniond orientation = copy_imu ? imu_.orientation : orientation_.orientation();
  const Eigen::Matrix3d R = orientation.toRotationMatrix();
  const Eigen::Vector3d p = position_.position();
  const Eigen::Vector3d v = position_.velocity();

  out_.stamp_ns = in.stamp_ns;
  out_.position = p;
  out_.orientation = orientation;
  out_.linear_velocity = v;
  out_.angular_velocity = omega;
  out_.com_position = p + R * com_base_;
  out_.com_velocity = v + R * (omega.cross(com_base_) + com_rel_vel_base_);
  for (int i = 0; i < model::kNumLegs; ++i) {
    out_.feet_position_base[i] = foot_base_[i];
    out_.feet_position_world[i] = p + R * foot_base_[i];
    out_.foot_force_world[i] = R * foot_force_base_[i];
  }
  const model::StanceSet& contact = contacts_.contact();
  out_.contact = contact;
  out_.stance_count = 0;
  for (bool c : contact) out_.stance_count += c ? 1 : 0;

  // Support line: exactly one diagonal pair (LF-RH or RF-LH) in contact.
  const auto L = [](model::Leg leg) { return model::leg_index(leg); };
  int first = -1, second = -1;
  if (out_.stance_count == 2) {
    if (contact[L(model::Leg::LF)] && contact[L(model::Leg::RH)]) {
      first = L(model::Leg::LF);
      second = L(model::Leg::RH);
    } else if (contact[L(model::Leg::RF)] && contact[L(model::Leg::LH)]) {
      first = L(model::Leg::RF);
      second = L(model::Leg::LH);
    }
  }
  out_.support_line_valid = first >= 0;
  if (out_.support_line_valid) {
    out_.support_line[0] = out_.feet_position_world[first];
    out_.support_line[1] = out_.feet_position_world[second];
  } else {
    out_.support_line[0].setZero();
    out_.support_line[1].setZero();
  }

  out_.gyro_bias = orientation_.gyro_bias();
  out_.accel_bias = position_.accel_bias();
  out_.converged = stance_time_s_ >= params_.converge_time_s && orientation_.aligned() &&
                   position_.velocity_variance_trace() < params_.converge_velocity_var &&
                   position_.relative_position_variance_trace(contact) < params_.converge_position_var;
  if (out_.converged)
    com_offset_.update(out_.feet_position_world, out_.foot_force_world, contact, out_.com_position, R, v.norm(),
                       omega.norm(), model_.total_mass() * model_.gravity().norm(), dt);
  out_.com_offset_base = com_offset_.offset_base();
  out_.com_offset_valid = com_offset_.valid();
}

}  // namespace hyq::estimator
