#pragma once
// The quintic blend of the motion generator's trajectories: s(tau) from 0 to
// 1 over tau in [0, 1] with zero velocity and acceleration at both ends, and
// its first and second derivatives with respect to tau (clamped outside).
namespace hyq::motion_generator {

inline void quintic(double tau, double& s, double& ds, double& dds) {
  if (tau <= 0.0 || tau >= 1.0) {
    s = tau <= 0.0 ? 0.0 : 1.0;
    ds = dds = 0.0;
    return;
  }
  const double t2 = tau * tau, t3 = t2 * tau;
  s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  ds = 30.0 * t2 * (1.0 - tau) * (1.0 - tau);
  dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau);
}

}  // namespace hyq::motion_generator
