#pragma once
// The virtual model's dynamics from the full floating-base model (docs/balance_controller.md §5,
// paper eq. 22) and the balancing physics (docs/balance_controller.md §1):
//   Hv = G^T H G,  Cv = G^T (C + H g)         (C = nle, gravity included)
//   J_d = n^T J_com G,  J_d_dot y_dot = n^T (J_com g + J_com_dot v)
//   L = angular momentum of the whole robot about the support line (= (G^T H v)_p)
//   L_dot = -m g d,  L_ddot = -m g d_dot,     d = n . (CoM - pivot)
//   T_c^2 = -H_pp / (m g J_dp),  G_v = J_dh - J_dp H_ph / H_pp,
//   Y1 = 1 / (m g T_c^2 G_v),  Y2 = -1 / (m g G_v)
// T_c and G_v use the pivot/hip block of Hv with the motion coordinates y_m
// (and y_0) locked: the 2-DoF plant of docs/balance_controller.md §1 with y_m held by the motion
// controller. With y_m locked, y_h_dot = Y1 L + Y2 L_ddot.
#include <Eigen/Core>

#include "hyq/balancer/kinematic_mapping.hpp"
#include "hyq/balancer/types.hpp"
#include "hyq/model/data.hpp"

namespace hyq::balancer {

struct VirtualDynamics {
  VirtualMatrix Hv = VirtualMatrix::Zero();
  VirtualVector Cv = VirtualVector::Zero();
  VirtualRow J_d = VirtualRow::Zero();  ///< d_dot = J_d y_dot
  double Jd_dot_yd = 0.0;               ///< d_ddot = J_d y_ddot + Jd_dot_yd
  double mass = 0.0, gravity = 0.0;     ///< m, g = |gravity|
  double L = 0.0, L_dot = 0.0, L_ddot = 0.0;
  double d = 0.0, d_dot = 0.0;  ///< CoM distance across the line (along n) and its rate
  double T_c2 = 0.0;            ///< T_c^2 (may be <= 0: not balanceable)
  double T_c = 0.0;             ///< sqrt(T_c^2) when positive, else 0
  double G_v = 0.0;
  double Y1 = 0.0, Y2 = 0.0;  ///< 0 unless T_c^2 > 0 and G_v != 0
};

/// `data` must hold compute_all_terms(q, v) for the feet-fixed v = G_j y_dot and
/// m.g (compute_mapping_bias) for the same y_dot.
void compute_virtual_dynamics(const model::Data& data, const KinematicMapping& m, double gravity, VirtualDynamics& vd);

}  // namespace hyq::balancer
