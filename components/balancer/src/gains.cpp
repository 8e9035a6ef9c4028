// Pole-placement gains of the four-term balance law (docs/balance_controller.md §2).
#include "hyq/balancer/gains.hpp"

namespace hyq::balancer {

FourTermGains four_term_gains_from_polynomial(double a3, double a2, double a1, double a0, double T_c2, double Y1) {
  FourTermGains k;
  k.k_DD = -a3;
  k.k_L = -a1;
  k.k_q = -a0 / Y1;
  k.k_D = -a2 - a0 * T_c2;
  return k;
}

FourTermGains four_term_gains(double p, double T_c2, double Y1) {
  const double p2 = p * p;
  FourTermGains k = four_term_gains_from_polynomial(4.0 * p, 6.0 * p2, 4.0 * p2 * p, p2 * p2, T_c2, Y1);
  k.p = p;
  return k;
}

}  // namespace hyq::balancer
