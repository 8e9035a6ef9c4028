// Combined solve, paper eq. (23).
#include "hyq/balancer/balance_solve.hpp"

#include <cmath>

namespace hyq::balancer {

bool solve_balance(const VirtualMatrix& Hv, const VirtualVector& Cv, double L_dddot, const MotionVector& ydd_m,
                   double gravity, BalanceSolution& out, double min_abs_det) {
  out.ok = false;
  out.tau0 = -L_dddot / gravity;
  const double a00 = Hv(kY0, kYp), a01 = Hv(kY0, kYh);
  const double a10 = Hv(kYp, kYp), a11 = Hv(kYp, kYh);
  const double b0 = out.tau0 - Cv[kY0] - Hv.block<1, kNumMotion>(kY0, kYm).dot(ydd_m);
  const double b1 = -Cv[kYp] - Hv.block<1, kNumMotion>(kYp, kYm).dot(ydd_m);
  out.det = a00 * a11 - a01 * a10;
  if (!(std::abs(out.det) > min_abs_det)) return false;
  out.ydd.setZero();
  out.ydd[kYp] = (b0 * a11 - a01 * b1) / out.det;
  out.ydd[kYh] = (a00 * b1 - a10 * b0) / out.det;
  out.ydd.tail<kNumMotion>() = ydd_m;
  out.w.noalias() = Hv * out.ydd;
  out.w += Cv;
  out.ok = true;
  return true;
}

}  // namespace hyq::balancer
