// Gravity compensation over the stance feet (method in gravity_compensation.hpp).
#include "hyq/model/gravity_compensation.hpp"

#include <Eigen/Eigenvalues>

#include "detail.hpp"
#include "hyq/model/dynamics.hpp"
#include "hyq/model/kinematics.hpp"

namespace hyq::model {

void compute_gravity_compensation(const Model& model, Data& data, const ConfigVector& q, const StanceSet& stance,
                                  GravityCompensation& out) {
  forward_kinematics(model, data, q);
  foot_jacobians_from_kinematics(model, data, false);
  gravity_from_kinematics(model, data);
  const SE3& base = data.oMi[0];

  int n = 0;
  Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();
  for (int k = 0; k < kNumLegs; ++k)
    if (stance[static_cast<size_t>(k)]) {
      p_ref += data.foot_pos_world[k];
      ++n;
    }
  if (n > 0)
    p_ref /= n;
  else
    p_ref = base.p;
  out.num_stance = n;
  out.reference_point = p_ref;

  // Base wrench the feet must carry: g's floating-base rows, in world axes, about p_ref.
  const Eigen::Vector3d F = base.R * data.g.head<3>();
  const Eigen::Vector3d N = base.R * data.g.segment<3>(3) + (base.p - p_ref).cross(F);
  Vector6d w;
  w << F, N;

  // Wrench matrix A (6 x 12, zero columns for swing feet): lambda -> [sum lambda; sum r x lambda].
  Eigen::Matrix<double, 6, 3 * kNumLegs> A = Eigen::Matrix<double, 6, 3 * kNumLegs>::Zero();
  for (int k = 0; k < kNumLegs; ++k)
    if (stance[static_cast<size_t>(k)]) {
      A.block<3, 3>(0, 3 * k).setIdentity();
      A.block<3, 3>(3, 3 * k) = skew(data.foot_pos_world[k] - p_ref);
    }
  // Minimum-norm least squares: lambda = A^T (A A^T)^+ w.
  const Matrix6d AAt = A * A.transpose();
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(AAt);
  const Vector6d& ev = es.eigenvalues();
  const double tol = 1e-10 * std::max(1.0, ev.cwiseAbs().maxCoeff());
  Vector6d y = es.eigenvectors().transpose() * w;
  for (int i = 0; i < 6; ++i) y[i] = ev[i] > tol ? y[i] / ev[i] : 0.0;
  const Vector6d y_full = es.eigenvectors() * y;
  const Eigen::Matrix<double, 3 * kNumLegs, 1> lambda = A.transpose() * y_full;
  out.residual = w - A * lambda;

  out.tau = data.g.tail<kNumJoints>();
  for (int k = 0; k < kNumLegs; ++k) {
    out.foot_force[static_cast<size_t>(k)] = lambda.segment<3>(3 * k);
    if (stance[static_cast<size_t>(k)])
      out.tau.noalias() -= data.J_foot_world[k].rightCols<kNumJoints>().transpose() * lambda.segment<3>(3 * k);
  }
  const double scale = model.total_mass() * model.gravity().norm();
  out.balanced = out.residual.norm() <= 1e-9 * scale * (1.0 + p_ref.norm());
}

}  // namespace hyq::model
