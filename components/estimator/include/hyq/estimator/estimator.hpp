#pragma once
// Proprioceptive state estimator of HyQ (in the spirit of Pronto, Nobili et
// al. 2017): runs on each joint state + IMU pair and outputs the base state.
//
//   orientation  OrientationFilter (Mahony 2008): gyro integration corrected
//                by the IMU orientation, or by gravity (accelerometer minus the
//                base acceleration) and the stance footholds (yaw); gyro bias.
//   contacts     ContactDetector on the estimated ground reaction forces
//                f_i = -J_i^-T (tau_i - h_i) (model's non_linear_effects, qdd ignored).
//   p, v         LegOdometryFilter (Bloesch 2013 without orientation): IMU
//                acceleration as input, stance-foot kinematics and leg-odometry
//                velocity as measurements; accelerometer bias. The foot states
//                are the sphere centres, which roll: a stance centre moves with
//                r (omega_shank x e_up) (params.foot_rolling_compensation).
//   CoM, feet    rigid-body model at the estimated pose and twist.
//
// Pinocchio-like split: the Model and the params are immutable and outlive the
// Estimator; all workspace is preallocated at construction, step() does not
// allocate. No clock, no I/O: dt comes from the stamps.
//
// Frames: world = z up, gravity (0, 0, -9.81); base = the URDF root link (IMU
// frame = base frame on HyQ). At (re)initialisation the world is fixed so that
// the base is at (initial_position_xy, z) with z such that the ground (foot
// centres minus foot_radius) of the stance feet is at height 0, and the yaw is
// the IMU's (with its orientation) or 0 (without).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>

#include "hyq/estimator/contact_detector.hpp"
#include "hyq/estimator/leg_odometry_filter.hpp"
#include "hyq/estimator/orientation_filter.hpp"
#include "hyq/estimator/params.hpp"
#include "hyq/model/data.hpp"
#include "hyq/model/model.hpp"
#include "hyq/model/types.hpp"

namespace hyq::estimator {

/// One joint state + IMU sample.
struct EstimatorInput {
  int64_t stamp_ns = 0;                                 ///< robot time of the joint state [ns]
  model::JointVector q = model::JointVector::Zero();    ///< encoders [rad], joint order of types.hpp
  model::JointVector qd = model::JointVector::Zero();   ///< joint rates [rad/s]
  model::JointVector tau = model::JointVector::Zero();  ///< measured (applied) torque [N m]
  bool imu_has_orientation = false;
  Eigen::Quaterniond imu_orientation = Eigen::Quaterniond::Identity();  ///< IMU frame in world, w x y z
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();                       ///< angular velocity [rad/s], IMU frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();                      ///< specific force (a - g) [m/s^2], IMU frame
  /// Where the IMU is on the trunk: its frame in the base frame (as the
  /// backend reports it). gyro, accel and imu_orientation are the IMU frame's.
  Eigen::Vector3d imu_mount_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond imu_mount_orientation = Eigen::Quaterniond::Identity();
};

/// An IMU sample moved to the base origin and frame.
struct BaseImu {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< base frame [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< specific force of the base origin, base frame [m/s^2]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< base -> world
};
/// The rates and the orientation are rotated by the mount; the specific
/// force loses the lever arm's terms w x (w x r) + alpha x r, alpha the
/// difference of this and the previous base-frame gyro sample over dt
/// (nullptr: none yet, the tangential term is left). Differencing the gyro
/// is noisy (0.017 rad/s at 1 kHz -> 24 rad/s^2), but the position filter
/// integrates the specific force, and the integral of a difference is the
/// difference of its ends: the velocity sees only w x r's own noise.
BaseImu imu_at_base(const EstimatorInput& in, const Eigen::Vector3d* previous_gyro_base, double dt);

struct EstimatorOutput {
  int64_t stamp_ns = 0;  ///< of the last accepted input
  bool converged = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< base origin, world [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< base -> world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< of the base origin, world [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< base frame [rad/s] (gyro - bias)
  Eigen::Vector3d com_position = Eigen::Vector3d::Zero();           ///< world [m]
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();           ///< world [m/s]
  /// Foot (sphere centre) positions from the kinematics at the estimated pose,
  /// lf, rf, lh, rh: world [m] and base frame [m].
  std::array<Eigen::Vector3d, model::kNumLegs> feet_position_world = model::zero_per_leg(),
                                               feet_position_base = model::zero_per_leg();
  /// Estimated ground reaction force on each foot, world axes [N] (qdd ignored).
  std::array<Eigen::Vector3d, model::kNumLegs> foot_force_world = model::zero_per_leg();
  model::StanceSet contact{false, false, false, false};
  /// True when exactly one diagonal pair (LF-RH or RF-LH) is in contact and
  /// no other foot: support_line = those two feet (sphere centres), world,
  /// the lower leg index first (LF then RH, or RF then LH).
  bool support_line_valid = false;
  Eigen::Vector3d support_line[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   ///< estimated, base frame [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  ///< estimated, base frame [m/s^2]
  int stance_count = 0;                                  ///< feet in contact
  /// The true CoM minus the model's, base frame (z = 0), from the centre of
  /// pressure while converged and standing still on three feet or more;
  /// valid after one time constant of that (ComOffsetEstimator).
  Eigen::Vector3d com_offset_base = Eigen::Vector3d::Zero();
  bool com_offset_valid = false;
};

enum class StepVerdict { Ok, Rejected /* NaN/Inf/bad dt/bad quaternion */ };

/// Why the last step() was rejected (None after an accepted one).
enum class RejectReason {
  None,
  NonFinite,      ///< NaN or Inf in any field
  NonPositiveDt,  ///< stamp not after the last accepted one
  DtTooLarge,     ///< gap above max_dt_s: the caller should reset()
  BadQuaternion,  ///< the IMU mount, or the IMU orientation when used: | |q| - 1 | > tolerance
};
const char* to_string(RejectReason reason);

class Estimator {
 public:
  /// Throws std::invalid_argument when validate_params(params) finds a problem
  /// (or the model has zero gravity).
  /// model (and its lifetime) is the caller's; params are copied.
  Estimator(const model::Model& model, const EstimatorParams& params);
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// Forget everything; the next step re-initialises (e.g. new backend session).
  void reset();
  /// One sample; dt from consecutive stamps; the first step after construction
  /// or reset() initialises. A rejected sample changes nothing.
  StepVerdict step(const EstimatorInput& in);
  const EstimatorOutput& output() const { return out_; }

  bool initialised() const { return initialised_; }
  RejectReason last_reject_reason() const { return last_reject_; }
  const EstimatorParams& params() const { return params_; }
  const OrientationFilter& orientation_filter() const { return orientation_; }
  const LegOdometryFilter& position_filter() const { return position_; }
  /// Time with >= 2 stance feet since the last reset [s].
  double stance_time() const { return stance_time_s_; }

 private:
  RejectReason validate(const EstimatorInput& in, double& dt) const;
  bool imu_orientation_used(const EstimatorInput& in) const {
    return params_.use_imu_orientation && in.imu_has_orientation;
  }
  /// FK, foot Jacobians, CoM and bias torques at the given base pose and twist
  /// with the measured joints; then foot forces (world axes with R) and the
  /// per-foot kinematic quantities.
  void compute_kinematics_and_forces(const EstimatorInput& in, const Eigen::Vector3d& position,
                                     const Eigen::Matrix3d& R, const Eigen::Vector3d& linear_velocity_world,
                                     const Eigen::Vector3d& angular_velocity_body);
  /// Rolling foot-centre velocities foot_roll_vel_world_ (world) for the base
  /// orientation R and angular velocity omega_body (base frame), with the
  /// shank rates of the last compute_kinematics_and_forces; zero when disabled.
  void compute_rolling_velocities(const Eigen::Matrix3d& R, const Eigen::Vector3d& omega_body);
  bool rolling_compensated() const { return params_.foot_rolling_compensation && params_.foot_radius > 0.0; }
  void initialise(const EstimatorInput& in);
  BaseImu imu_;                                                   ///< this step's IMU sample at the base (imu_at_base)
  Eigen::Vector3d previous_gyro_base_ = Eigen::Vector3d::Zero();  ///< the last accepted sample's imu_.gyro
  void fill_output(const EstimatorInput& in, const Eigen::Vector3d& angular_velocity_body, double dt);

  const model::Model& model_;
  const EstimatorParams params_;
  model::Data data_;
  OrientationFilter orientation_;
  LegOdometryFilter position_;
  ContactDetector contacts_;
  ComOffsetEstimator com_offset_;
  EstimatorOutput out_;

  bool initialised_ = false;
  int64_t last_stamp_ns_ = 0;
  double stance_time_s_ = 0.0;
  double since_contact_change_s_ = 0.0;  ///< time the contact set has stayed as it is
  RejectReason last_reject_ = RejectReason::None;

  // Per-step workspace (valid after compute_kinematics_and_forces).
  model::ConfigVector q_fk_;
  model::TangentVector v_fk_, zero_accel_;
  Eigen::Matrix3d R_fk_;
  Eigen::Vector3d p_fk_;
  FeetVectors foot_base_{};          ///< foot centre, base frame
  FeetVectors foot_rel_vel_base_{};  ///< J_i qd_i: foot velocity relative to the base, base frame
  FeetVectors foot_force_base_{};
  FeetVectors shank_rel_omega_base_{};  ///< lower-leg angular velocity relative to the base (joints), base frame
  FeetVectors foot_roll_vel_world_{};   ///< rolling velocity of each foot centre, world (compute_rolling_velocities)
  std::array<double, model::kNumLegs> normal_force_{};
  Eigen::Vector3d com_base_ = Eigen::Vector3d::Zero();          ///< CoM in the base frame
  Eigen::Vector3d com_rel_vel_base_ = Eigen::Vector3d::Zero();  ///< CoM velocity from the joints alone, base frame
};

}  // namespace hyq::estimator
