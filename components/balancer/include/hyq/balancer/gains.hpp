#pragma once
// The four-term balance law and its pole-placement gains (docs/balance_controller.md §2):
//   u = L_dddot = k_DD L_ddot + k_D L_dot + k_L L + k_q (y_h - y_c)
// Plant x = [L, L_dot, L_ddot, y_h], x_dot = [L_dot, L_ddot, u, Y1 L + Y2 L_ddot];
// closed-loop characteristic polynomial
//   s^4 - k_DD s^3 - (k_D + k_q Y2) s^2 - k_L s - k_q Y1 = s^4 + a3 s^3 + a2 s^2 + a1 s + a0
// => k_DD = -a3, k_L = -a1, k_q = -a0 / Y1, k_D = -a2 - a0 T_c^2  (Y2 / Y1 = -T_c^2).
// Recomputed every cycle (T_c, Y1 change with the posture: gain scheduling).

namespace hyq::balancer {

struct FourTermGains {
  double k_DD = 0.0, k_D = 0.0, k_L = 0.0, k_q = 0.0;
  double p = 0.0;  ///< the pole (all four at -p), 0 when built from a polynomial
};

/// All four closed-loop poles at -p (a3 = 4p, a2 = 6p^2, a1 = 4p^3, a0 = p^4).
/// Needs T_c2 > 0 and Y1 != 0 (checked by the caller).
FourTermGains four_term_gains(double p, double T_c2, double Y1);
/// Any desired polynomial s^4 + a3 s^3 + a2 s^2 + a1 s + a0.
FourTermGains four_term_gains_from_polynomial(double a3, double a2, double a1, double a0, double T_c2, double Y1);

/// u = L_dddot (docs/balance_controller.md §2).
inline double balance_law(const FourTermGains& k, double L, double L_dot, double L_ddot, double y_h, double y_c) {
  return k.k_DD * L_ddot + k.k_D * L_dot + k.k_L * L + k.k_q * (y_h - y_c);
}

}  // namespace hyq::balancer
