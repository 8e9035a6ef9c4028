#pragma once
// Base orientation and gyro bias: Mahony, Hamel, Pflimlin 2008, "Nonlinear
// complementary filters on the special orthogonal group", explicit
// complementary filter with bias (their eq. 32):
//   R_dot = R [omega_y - b + kp w_mes]x,   b_dot = -ki w_mes,
//   w_mes = sum_i k_i v_i x v_hat_i  (v_i measured in the body frame, v_hat_i = R^T v0_i),
// or, with a measured orientation R_y, w_mes = vex(Pa(R^T R_y)) (their eq. 13,
// implemented as the rotation vector of R^T R_y).
// Used measurements (each a separate call, applied in turn):
//  - the IMU's own orientation (when present and enabled);
//  - else the gravity direction: the specific force minus the base
//    acceleration (from the derivative of the leg-odometry velocity), both
//    low-passed by the same filter so their lags cancel;
//  - else (also) the stance footholds: the centred foot positions measured in
//    the base frame vs. the footholds stored at touch-down (world; yaw only:
//    the tilt has gravity). They make the yaw-rate bias observable.
// Base frame = IMU frame on HyQ. Rotation R: base -> world. No allocation.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

#include "hyq/estimator/params.hpp"
#include "hyq/model/types.hpp"

namespace hyq::estimator {

using FeetVectors = std::array<Eigen::Vector3d, model::kNumLegs>;

class OrientationFilter {
 public:
  /// params must outlive the filter; gravity_world: the model's gravity (z down).
  OrientationFilter(const EstimatorParams& params, const Eigen::Vector3d& gravity_world)
      : params_(&params), gravity_(gravity_world) {}

  /// Start from an orientation (base -> world) and a gyro bias [rad/s];
  /// specific_force_body: this sample's accelerometer (seeds its low-pass).
  void initialise(const Eigen::Quaterniond& orientation, const Eigen::Vector3d& gyro_bias,
                  const Eigen::Vector3d& specific_force_body);

  /// Gyro integration over dt: R <- R exp([gyro - b]x dt). The alignment's
  /// time runs only with standing (the caller's judgement).
  void predict(const Eigen::Vector3d& gyro, double dt, bool standing = true);

  /// Mahony correction towards a measured orientation (base -> world).
  void correct_with_orientation(const Eigen::Quaterniond& measured, double dt);

  /// Feed the gravity-direction reference (call every step, so its low-pass
  /// stays current) and, if apply, correct the tilt towards it.
  /// specific_force_body: accelerometer [m/s^2]; odometry_velocity_world: the
  /// leg-odometry base velocity, or nullptr with no stance foot (the reference
  /// then follows the accelerometer: no correction). Returns whether a
  /// correction was applied (false when outside gravity_tolerance).
  bool correct_with_gravity(const Eigen::Vector3d& specific_force_body, const Eigen::Vector3d* odometry_velocity_world,
                            double dt, bool apply);

  /// Restart the gravity reference from "no information" (its low-passes at
  /// the accelerometer's own acceleration): a change of contact set (a
  /// landing above all) steps the leg-odometry velocity without a matching
  /// step in the specific force, and the low-pass would hold that step as a
  /// tilt for several time constants.
  void restart_gravity_reference(const Eigen::Vector3d& specific_force_body);

  /// Yaw correction towards the stance footholds. The filter keeps its own
  /// footholds: a foot entering stance is placed at p + R_ref feet_base[i],
  /// averaged over foothold_settle_time_s, then held until it leaves stance,
  /// so later orientation errors do not move it. R_ref and p are the pose the
  /// settled feet imply (the orientation without their yaw error; the base
  /// position from their kinematics), or the estimate and base_position_world
  /// when none is settled: the footholds form a chain, as the foot states of
  /// Bloesch 2013 do. With >= 2 settled feet and apply, their centred
  /// footholds (world) and measured positions (base frame) give the yaw
  /// error. Returns whether a correction was applied.
  /// foot_velocity_world (optional): the known velocity of each stance foot
  /// (world; the rolling of the foot centres): a held foothold moves by it
  /// times dt, as the filter's foot states do.
  bool correct_yaw_with_footholds(const FeetVectors& feet_base, const Eigen::Vector3d& base_position_world,
                                  const model::StanceSet& stance, double dt, bool apply,
                                  const FeetVectors* foot_velocity_world = nullptr);

  /// The angular velocity of the estimated orientation over the last step
  /// (base frame): gyro - bias (before the step's corrections) + the
  /// corrections' rates. The derivative of R p^B uses this one, so the leg
  /// odometry stays consistent with the kinematics while the bias converges.
  const Eigen::Vector3d& estimate_rate() const { return estimate_rate_; }

  const Eigen::Quaterniond& orientation() const { return orientation_; }
  Eigen::Matrix3d rotation() const { return orientation_.toRotationMatrix(); }
  const Eigen::Vector3d& gyro_bias() const { return bias_; }
  /// Whether the alignment (params alignment_s after initialise) is over.
  bool aligned() const { return elapsed_s_ >= params_->alignment_s - 1e-9; }  // 1e-9: a sum of dt
  /// Bias-corrected angular velocity for a gyro sample (base frame).
  Eigen::Vector3d angular_velocity(const Eigen::Vector3d& gyro) const { return gyro - bias_; }

  /// The filtered gravity direction used by correct_with_gravity (world, up,
  /// m/s^2); for tests and diagnostics.
  Eigen::Vector3d filtered_gravity_reference() const { return force_lpf2_ - accel_lpf2_; }

 private:
  /// R <- R exp([kp e]x dt), b <- b - ki e dt (e in the base frame).
  /// align: the alignment's faster gains apply while it lasts;
  /// learn_only_slow: the bias learns only below bias_learning_max_rate.
  void apply_correction(const Eigen::Vector3d& error_body, double kp, double ki, double dt, bool align = true,
                        bool learn_only_slow = false);
  void clamp_bias();

  const EstimatorParams* params_;
  Eigen::Vector3d gravity_;
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  double elapsed_s_ = 0.0;  // standing time since initialise (sum of predict's dt while standing)
  // Gravity reference: two first-order low-pass stages of the world-frame
  // specific force R f and of the odometry acceleration dv/dt.
  Eigen::Vector3d force_lpf1_ = Eigen::Vector3d::Zero(), force_lpf2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_lpf1_ = Eigen::Vector3d::Zero(), accel_lpf2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference_velocity_ = Eigen::Vector3d::Zero();
  bool have_reference_velocity_ = false;
  // Footholds held for the yaw correction (world), per foot.
  FeetVectors footholds_{};
  model::StanceSet held_{false, false, false, false};     // in stance, foothold stored
  model::StanceSet settled_{false, false, false, false};  // averaged long enough to count
  std::array<int, model::kNumLegs> settle_samples_{};
  std::array<double, model::kNumLegs> settle_time_{};
  Eigen::Vector3d estimate_rate_ = Eigen::Vector3d::Zero();
};

/// Rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion.
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q);
/// Unit quaternion of a rotation vector (exact exponential).
Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& w);
/// Orientation with roll and pitch such that the specific force (accelerometer
/// at rest: gravity reaction, pointing up) is vertical, and yaw 0
/// (URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Quaterniond orientation_from_gravity(const Eigen::Vector3d& specific_force_body);

}  // namespace hyq::estimator
