#pragma once
// Helpers for the generalized coordinates (see types.hpp for the convention).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hyq/model/types.hpp"

namespace hyq::model {

/// Base at the world origin, identity orientation, all joints zero.
ConfigVector neutral_configuration();
/// The nominal "home" posture of hyq-parameters.md: haa -0.2 for every leg;
/// hfe 0.75 front, -0.75 hind; kfe -1.5 front, 1.5 hind.
JointVector home_joint_positions();
/// q from base position, orientation (normalized here) and joint angles.
ConfigVector make_configuration(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                                const JointVector& joints);
/// q from [position (3), roll, pitch, yaw (URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)), joints (12)].
ConfigVector configuration_from_rpy(const RpyConfigVector& x);
/// Inverse of configuration_from_rpy (yaw, roll in (-pi, pi], pitch in [-pi/2, pi/2]).
RpyConfigVector configuration_to_rpy(const ConfigVector& q);

Eigen::Matrix3d rpy_to_rotation(const Eigen::Vector3d& rpy);
Eigen::Vector3d rotation_to_rpy(const Eigen::Matrix3d& R);
inline Eigen::Quaterniond base_quaternion(const ConfigVector& q) { return {q[3], q[4], q[5], q[6]}; }
inline auto joint_positions(const ConfigVector& q) { return q.tail<kNumJoints>(); }

/// Normalize the quaternion part in place.
void normalize_configuration(ConfigVector& q);

/// q_out = q (+) v*dt: the exact motion for a constant v over dt. The base
/// follows the SE(3) exponential of the body twist (v_lin, omega)*dt, joints
/// q_j + v_j dt. q_out may alias q. No allocation.
void integrate(const ConfigVector& q, const TangentVector& v, double dt, ConfigVector& q_out);
inline ConfigVector integrate(const ConfigVector& q, const TangentVector& v, double dt) {
  ConfigVector r;
  integrate(q, v, dt, r);
  return r;
}

/// Time derivative of q in the embedding R^19 for velocity v:
/// p_dot = R v_lin, quat_dot = 1/2 quat (x) (0, omega), joints_dot = v_j.
/// (For integrating with standard ODE solvers, e.g. RK4 in tests.)
ConfigVector configuration_derivative(const ConfigVector& q, const TangentVector& v);

}  // namespace hyq::model
