// Virtual pendulum states, eqs. (1)-(5) (derivation in virtual_states.hpp).
#include "hyq/balancer/virtual_states.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace hyq::balancer {

VirtualPendulumState compute_virtual_states(const Eigen::Vector3d& p_f1, const Eigen::Vector3d& p_f2,
                                            const Eigen::Vector3d& v_f1, const Eigen::Vector3d& v_f2,
                                            const Eigen::Vector3d& up, const Eigen::Vector3d& omega) {
  VirtualPendulumState s;
  const Eigen::Vector3d delta = p_f1 - p_f2;
  s.phi_t = std::atan2(delta.y(), delta.x());  // eq. (1)
  s.foot_distance = delta.norm();
  if (!(s.foot_distance > 1e-9)) return s;

  // vtorso axes (rows of E_phi_t) and their rates.
  const Eigen::Vector3d a = delta / s.foot_distance;
  const Eigen::Vector3d a_dot = (v_f1 - v_f2 - a * a.dot(v_f1 - v_f2)) / s.foot_distance;
  const Eigen::Vector3d zt = Eigen::Vector3d::UnitZ() - a.z() * a;
  const double nz = zt.norm();
  if (!(nz > 1e-9)) return s;
  const Eigen::Vector3d z = zt / nz;
  const Eigen::Vector3d zt_dot = -a_dot.z() * a - a.z() * a_dot;
  const Eigen::Vector3d z_dot = (zt_dot - z * z.dot(zt_dot)) / nz;
  const Eigen::Vector3d y = z.cross(a);
  const Eigen::Vector3d y_dot = z_dot.cross(a) + z.cross(a_dot);
  s.E.row(0) = a.transpose();
  s.E.row(1) = y.transpose();
  s.E.row(2) = z.transpose();
  s.a_base = a;

  // Pivot: midpoint of the stance feet; eqs. (4)-(5).
  const Eigen::Vector3d p = 0.5 * (p_f1 + p_f2);
  const Eigen::Vector3d p_dot = 0.5 * (v_f1 + v_f2);
  s.pivot_base = p;
  s.pivot_vtorso = s.E * p;
  const double py = s.pivot_vtorso.y(), pz = s.pivot_vtorso.z();
  const double vy = y_dot.dot(p) + y.dot(p_dot), vz = z_dot.dot(p) + z.dot(p_dot);
  const double r2 = py * py + pz * pz;
  if (!(r2 > 1e-12)) return s;
  s.y_h = std::atan2(-py, -pz);       // eq. (4)
  s.yd_h = (pz * vy - py * vz) / r2;  // eq. (5)

  // eqs. (3), (2): torso angle about the line from the up vector.
  const Eigen::Vector3d up_dot = up.cross(omega);  // d/dt (R^T e_z)
  s.up_vtorso = s.E * up;
  const double uy = s.up_vtorso.y(), uz = s.up_vtorso.z();
  const double uy_dot = y_dot.dot(up) + y.dot(up_dot), uz_dot = z_dot.dot(up) + z.dot(up_dot);
  const double u2 = uy * uy + uz * uz;
  if (!(u2 > 1e-12)) return s;
  s.psi = std::atan2(uy, uz);                    // eq. (3)
  s.psi_dot = (uz * uy_dot - uy * uz_dot) / u2;  // eq. (2), exact
  s.psi_dot_eq2 = a.dot(omega);                  // eq. (2) as printed: (E omega)_x
  s.y_p = s.psi - s.y_h;
  s.yd_p = s.psi_dot - s.yd_h;
  s.valid = true;
  return s;
}

}  // namespace hyq::balancer
