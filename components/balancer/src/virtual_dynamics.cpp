// Virtual model dynamics from the full model (virtual_dynamics.hpp).
#include "hyq/balancer/virtual_dynamics.hpp"

#include <cmath>

#include "hyq/model/kinematics.hpp"

namespace hyq::balancer {

void compute_virtual_dynamics(const model::Data& data, const KinematicMapping& m, double gravity, VirtualDynamics& vd) {
  const MappingMatrix HG = data.M * m.G;
  vd.Hv.noalias() = m.G.transpose() * HG;
  const model::TangentVector c = data.nle + data.M * m.g;
  vd.Cv.noalias() = m.G.transpose() * c;
  const Eigen::Vector3d& n = m.line.n;
  vd.J_d.noalias() = (n.transpose() * data.J_com) * m.G;
  vd.Jd_dot_yd = n.dot(data.J_com * m.g + data.com_Jdot_v);
  vd.mass = data.mass;
  vd.gravity = gravity;
  const double mg = vd.mass * gravity;
  vd.L = model::angular_momentum_about_axis(data, m.line.pivot, m.line.a);
  vd.d = n.dot(data.com - m.line.pivot);
  vd.d_dot = n.dot(data.com_vel);
  vd.L_dot = -mg * vd.d;
  vd.L_ddot = -mg * vd.d_dot;

  // 2-DoF pivot/hip block (y_m locked), docs/balance_controller.md §1.
  const double H_pp = vd.Hv(kYp, kYp), H_ph = vd.Hv(kYp, kYh);
  const double J_dp = vd.J_d[kYp], J_dh = vd.J_d[kYh];
  const double den = mg * J_dp;
  vd.T_c2 = den != 0.0 ? -H_pp / den : 0.0;
  vd.T_c = vd.T_c2 > 0.0 ? std::sqrt(vd.T_c2) : 0.0;
  vd.G_v = H_pp > 0.0 ? J_dh - J_dp * H_ph / H_pp : 0.0;
  if (vd.T_c2 > 0.0 && vd.G_v != 0.0) {
    vd.Y1 = 1.0 / (mg * vd.T_c2 * vd.G_v);
    vd.Y2 = -1.0 / (mg * vd.G_v);
  } else {
    vd.Y1 = vd.Y2 = 0.0;
  }
}

}  // namespace hyq::balancer
