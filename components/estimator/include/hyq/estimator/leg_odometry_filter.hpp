#pragma once
// Linear Kalman filter of the base position and velocity with the footholds,
// after Bloesch et al. 2013, "State estimation for legged robots - consistent
// fusion of leg kinematics and IMU", without the orientation in the state (it
// comes from the OrientationFilter, so the model is linear given R):
//   state x = [p (3), v (3), b_a (3), p_1 .. p_4 (4 x 3)]  (21), all world except
//   b_a (accelerometer bias, base frame).
// Process (their eq. 27-31 with R known):
//   p_dot = v,  v_dot = R (f - b_a) + g,  b_a_dot = w_ba,  p_i_dot = w_pi,
//   w_pi small for a stance foot (it stays where it is), large in swing.
// The foot states are the foot sphere centres; a known centre velocity u_i of
// a stance foot (rolling, see EstimatorParams::foot_rolling_compensation) may
// be given as an input: p_i_dot = u_i + w_pi.
// Measurements, for each stance foot i:
//   kinematics (their eq. 36):  R p_i^B(q) = p_i - p + n_kin;
//   leg odometry:               u_i - R (J_i qd_i + w x p_i^B) = v + n_odo
//                               (u_i: the known centre velocity below, or 0;
//                               the caller forms this measurement).
// A foot touching down is re-anchored at its kinematic position, with the
// covariance of p + R p_i^B (a state augmentation). No allocation.
#include <Eigen/Core>

#include <array>

#include "hyq/estimator/params.hpp"
#include "hyq/model/types.hpp"

namespace hyq::estimator {

class LegOdometryFilter {
 public:
  static constexpr int kStateSize = 21;
  static constexpr int kPos = 0, kVel = 3, kAccelBias = 6, kFeet = 9;
  static constexpr int foot_index(int leg) { return kFeet + 3 * leg; }
  using StateVector = Eigen::Matrix<double, kStateSize, 1>;
  using Covariance = Eigen::Matrix<double, kStateSize, kStateSize>;

  /// params must outlive the filter; gravity_world: the model's gravity.
  LegOdometryFilter(const EstimatorParams& params, const Eigen::Vector3d& gravity_world)
      : params_(&params), gravity_(gravity_world) {}

  /// Base at position (world), velocity 0 ... from the params' initial stds;
  /// feet anchored at feet_world (kinematic positions, world).
  void initialise(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                  const std::array<Eigen::Vector3d, model::kNumLegs>& feet_world);

  /// Propagate over dt with the accelerometer (specific force, base frame) as
  /// input and the base orientation R (base -> world); stance selects the foot
  /// drift noise. stance_foot_velocity_world (optional): the known velocity of
  /// each stance foot centre (world; swing entries unused): the stance foot
  /// states move by it times dt (an input: the covariance is unchanged).
  void predict(const Eigen::Matrix3d& R, const Eigen::Vector3d& specific_force_body, const model::StanceSet& stance,
               double dt, const std::array<Eigen::Vector3d, model::kNumLegs>* stance_foot_velocity_world = nullptr);

  /// Touch-down: foot state <- p + relative_world, covariance of that sum.
  void anchor_foot(int leg, const Eigen::Vector3d& relative_world);

  /// Kinematic measurement of foot leg: relative_world = R p_i^B.
  void update_foot_position(int leg, const Eigen::Vector3d& relative_world);
  /// Leg-odometry velocity measurement (world).
  void update_velocity(const Eigen::Vector3d& velocity_world);

  /// Keep the covariance exactly symmetric (after the updates of a step).
  void symmetrize();

  Eigen::Vector3d position() const { return x_.segment<3>(kPos); }
  Eigen::Vector3d velocity() const { return x_.segment<3>(kVel); }
  Eigen::Vector3d accel_bias() const { return x_.segment<3>(kAccelBias); }
  Eigen::Vector3d foot(int leg) const { return x_.segment<3>(foot_index(leg)); }
  const StateVector& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  /// Trace of the velocity covariance [m^2/s^2].
  double velocity_variance_trace() const { return P_.block<3, 3>(kVel, kVel).trace(); }
  /// Trace of the covariance of p - mean of the feet with use[i] [m^2]; 0 feet: +inf.
  double relative_position_variance_trace(const model::StanceSet& use) const;

 private:
  /// x += K innovation, P -= K (P H^T)^T with K = P H^T S^-1.
  void apply_update(const Eigen::Matrix<double, kStateSize, 3>& PHt, const Eigen::Matrix3d& S,
                    const Eigen::Vector3d& innovation);

  const EstimatorParams* params_;
  Eigen::Vector3d gravity_;
  StateVector x_ = StateVector::Zero();
  Covariance P_ = Covariance::Identity();
};

}  // namespace hyq::estimator
