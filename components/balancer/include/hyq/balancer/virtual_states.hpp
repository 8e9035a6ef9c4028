#pragma once
// Sensor data -> virtual pendulum states (paper §IV-A, eqs. 1-5). Pure
// geometry in rtorso (= base) coordinates; signs as in types.hpp.
//
// vtorso: x = a_b, the support line direction in base coordinates (hind ->
// front foot); z = the base z axis made orthogonal to it; y = z x x. E (the
// paper's E_phi_t) maps rtorso to vtorso coordinates. When the line is level in
// the trunk frame (a_b,z = 0) this is exactly the rotation by phi_t (eq. 1)
// about z; otherwise it is its exact generalisation (x stays on the line).
//
//   eq. 3   y_p + y_h = atan2((E up)_y, (E up)_z)   (= asin((E up)_y) when (E up)_x = 0)
//   eq. 4   y_h = atan(p_y / p_z), branch atan2(-p_y, -p_z): y_h = 0 with the
//           pivot straight below the trunk origin; (p_x, p_y, p_z) = pivot in vtorso
//   eq. 5   y_h_dot = (p_z v_y - p_y v_z) / (p_y^2 + p_z^2), v = d/dt (p_y, p_z)
//   eq. 2   y_p_dot + y_h_dot = d/dt of eq. 3; equals (E omega)_x when the line
//           is level in the trunk frame and does not move relative to it.
// The rates are the exact time derivatives of eqs. 3-4, including the turning
// of vtorso when the feet move relative to the trunk (E_dot terms).
#include <Eigen/Core>

namespace hyq::balancer {

struct VirtualPendulumState {
  bool valid = false;                                      ///< feet apart and the trunk origin off the line
  double phi_t = 0.0;                                      ///< eq. 1: atan2(p_f1,y - p_f2,y, p_f1,x - p_f2,x)
  Eigen::Matrix3d E = Eigen::Matrix3d::Identity();         ///< rtorso -> vtorso
  Eigen::Vector3d a_base = Eigen::Vector3d::UnitX();       ///< line direction, base coordinates (E's first row)
  double foot_distance = 0.0;                              ///< |p_f1 - p_f2|
  Eigen::Vector3d pivot_base = Eigen::Vector3d::Zero();    ///< midpoint of the stance feet, base
  Eigen::Vector3d pivot_vtorso = Eigen::Vector3d::Zero();  ///< (p_x, p_y, p_z)
  Eigen::Vector3d up_vtorso = Eigen::Vector3d::UnitZ();    ///< E up
  double y_p = 0.0, y_h = 0.0;                             ///< eqs. 3-4
  double yd_p = 0.0, yd_h = 0.0;                           ///< eqs. 2, 5
  double psi = 0.0, psi_dot = 0.0;                         ///< y_p + y_h (torso angle about the line) and its rate
  double psi_dot_eq2 = 0.0;                                ///< the paper's (E omega)_x, for comparison
};

/// p_f1, p_f2: stance feet (front, hind) in base coordinates; v_f1, v_f2 their
/// velocities relative to the trunk in base coordinates (J_leg q_dot_leg);
/// up = R^T e_z; omega = base angular velocity, base coordinates.
VirtualPendulumState compute_virtual_states(const Eigen::Vector3d& p_f1, const Eigen::Vector3d& p_f2,
                                            const Eigen::Vector3d& v_f1, const Eigen::Vector3d& v_f2,
                                            const Eigen::Vector3d& up, const Eigen::Vector3d& omega);

}  // namespace hyq::balancer
