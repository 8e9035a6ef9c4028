#pragma once
// Combined balance + motion solve (paper eqs. 22-23). Unknowns y_ddot_p,
// y_ddot_h, w_h, w_m; given L_dddot (balance law) and y_ddot_m (motion
// controller), y_ddot_0 = 0. Rows 0 and p of Hv y_ddot + Cv = [tau_0; 0; w_h; w_m]:
//   H_0p yp'' + H_0h yh'' = -L_dddot / g - C_0 - H_0m ym''    (tau_0 = m d_ddot = -L_dddot / g)
//   H_pp yp'' + H_ph yh'' = -C_p - H_pm ym''                  (passive pivot)
// then w = rows h and m. The 2x2 determinant is -m H_pp G_v (H_0j = m J_d,j).
#include "hyq/balancer/types.hpp"

namespace hyq::balancer {

struct BalanceSolution {
  VirtualVector ydd = VirtualVector::Zero();  ///< [0, yp'', yh'', ym'']
  VirtualVector w = VirtualVector::Zero();    ///< Hv ydd + Cv = [tau_0, 0, w_h, w_m]
  double tau0 = 0.0;                          ///< -L_dddot / g: horizontal ground force along n
  double det = 0.0;
  bool ok = false;
};

/// Fails (ok = false, no division) when |det| <= min_abs_det.
bool solve_balance(const VirtualMatrix& Hv, const VirtualVector& Cv, double L_dddot, const MotionVector& ydd_m,
                   double gravity, BalanceSolution& out, double min_abs_det = 1e-12);

}  // namespace hyq::balancer
