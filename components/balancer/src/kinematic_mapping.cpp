// Kinematic mapping G_j, g_j and the chart q(y) (derivation in kinematic_mapping.hpp).
#include "hyq/balancer/kinematic_mapping.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "hyq/model/configuration.hpp"
#include "hyq/model/kinematics.hpp"

namespace hyq::balancer {

namespace {

inline int first_joint_of(model::Leg leg) { return model::joint_index(leg, model::LegJoint::HAA); }

}  // namespace

const char* to_string(MappingStatus s) {
  switch (s) {
    case MappingStatus::Ok:
      return "ok";
    case MappingStatus::BadLine:
      return "stance feet too close or support line vertical";
    case MappingStatus::TrunkOnLine:
      return "trunk origin on the support line or trunk z along it";
    case MappingStatus::SingularStanceLeg:
      return "stance leg Jacobian near singular";
  }
  return "unknown";
}

MappingStatus compute_mapping(const model::Data& data, const SupportLine& line, StancePair pair,
                              double min_inverse_condition, KinematicMapping& m) {
  m.line = line;
  m.legs = stance_legs(pair);
  if (!line.valid) return MappingStatus::BadLine;
  m.R = data.oMi[0].R;
  m.o = data.oMi[0].p;
  const model::Leg stance[2] = {m.legs.front, m.legs.hind};
  m.min_inverse_condition = 1.0;
  for (int i = 0; i < 2; ++i) {
    const model::LegJacobian lj = model::leg_jacobian(data, stance[i]);
    m.J[i] = lj.J;
    m.p_f[i] = data.foot_pos_base[model::leg_index(stance[i])];
    m.min_inverse_condition = std::min(m.min_inverse_condition, lj.inverse_condition);
  }
  if (!(m.min_inverse_condition >= min_inverse_condition) || m.min_inverse_condition <= 0.0)
    return MappingStatus::SingularStanceLeg;
  for (int i = 0; i < 2; ++i) m.J_inv[i] = m.J[i].inverse();  // G_a (eq. 16)

  const Eigen::Vector3d& a = line.a;
  const Eigen::Vector3d r = m.o - line.pivot;
  const Eigen::Vector3d lv = r - a * a.dot(r);
  m.l = lv.norm();
  m.trunk_z = m.R.col(2);
  const Eigen::Vector3d y1 = m.trunk_z.cross(a);
  if (!(m.l > 1e-6) || !(y1.norm() > 1e-6)) return MappingStatus::TrunkOnLine;
  m.l_hat = lv / m.l;
  m.l_perp = a.cross(m.l_hat);
  m.pitch_axis = y1.normalized();

  const Eigen::Matrix3d Rt = m.R.transpose();
  const Eigen::Vector3d a_b = Rt * a;
  MappingMatrix& G = m.G;
  G.setZero();
  G.block<3, 1>(0, kY0) = Rt * line.n;      // fictitious prismatic
  G.block<3, 1>(0, kYp) = Rt * a.cross(r);  // pivot: rotation about the line
  G.block<3, 1>(3, kYp) = a_b;              //   (eqs. 7-9: S_p)
  G.block<3, 1>(3, kYh) = a_b;              // hip: S_h through the trunk origin
  G.block<3, 1>(0, kYm + kMs) = a_b;
  G.block<3, 1>(0, kYm + kMl) = Rt * m.l_hat;
  G.block<3, 1>(3, kYm + kMpitch) = Rt * m.pitch_axis;
  G.block<3, 1>(3, kYm + kMyaw) = Eigen::Vector3d::UnitZ();
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      G(model::v_index_of_joint(first_joint_of(m.legs.swing[k]) + j), kYm + kMswing + 3 * k + j) = 1.0;
  // Stance legs, eqs. (12)-(18): q_dot_i = J_i^-1 G_fi v_t, G_fi v_t = -(v_o + omega x p_fi).
  for (int i = 0; i < 2; ++i) {
    const int row = model::v_index_of_joint(first_joint_of(stance[i]));
    for (int c = kYp; c < kYm + kMswing; ++c) {
      const Eigen::Vector3d vf = G.block<3, 1>(0, c) + G.block<3, 1>(3, c).cross(m.p_f[i]);
      G.block<3, 1>(row, c).noalias() = -(m.J_inv[i] * vf);
    }
  }
  return MappingStatus::Ok;
}

void compute_mapping_bias(const model::Data& data, const VirtualVector& yd, KinematicMapping& m) {
  const Eigen::Vector3d& a = m.line.a;
  const double yd_p = yd[kYp];
  const double psi_dot = yd[kYp] + yd[kYh];
  const double pitch_dot = yd[kYm + kMpitch], yaw_dot = yd[kYm + kMyaw], l_dot = yd[kYm + kMl];
  // Chart second derivatives at y_ddot = 0 (world), eqs. (9), (11): g_t.
  const Eigen::Vector3d o_dd = 2.0 * l_dot * yd_p * m.l_perp - m.l * yd_p * yd_p * m.l_hat;
  const Eigen::Vector3d w_d =
      psi_dot * pitch_dot * a.cross(m.pitch_axis) + yaw_dot * (a * psi_dot + m.pitch_axis * pitch_dot).cross(m.trunk_z);
  Eigen::Matrix<double, 6, 1> vb = m.G.topRightCorner<6, kNumVirtual - 1>() * yd.tail<kNumVirtual - 1>();
  const Eigen::Matrix3d Rt = m.R.transpose();
  model::TangentVector& g = m.g;
  g.setZero();
  const Eigen::Vector3d g_lin = Rt * o_dd - vb.tail<3>().cross(vb.head<3>());  // d/dt (R^T o_dot)
  const Eigen::Vector3d g_ang = Rt * w_d;
  g.head<3>() = g_lin;
  g.segment<3>(3) = g_ang;
  // Stance legs: zero foot acceleration (eqs. 13, 17: g_f, g_a).
  const model::Leg stance[2] = {m.legs.front, m.legs.hind};
  for (int i = 0; i < 2; ++i) {
    const int k = model::leg_index(stance[i]);
    const Eigen::Vector3d af = g_lin + g_ang.cross(m.p_f[i]) + Rt * data.foot_Jdot_v_world[k];
    g.segment<3>(model::v_index_of_joint(first_joint_of(stance[i]))).noalias() = -(m.J_inv[i] * af);
  }
}

VirtualVector decompose_velocity(const KinematicMapping& m, const model::TangentVector& v, double yd_p, double yd_h) {
  constexpr int kCols = kNumVirtual - 2;
  Eigen::Matrix<double, model::kNv, kCols> A;
  A.col(0) = m.G.col(kY0);
  A.rightCols<kNumMotion>() = m.G.rightCols<kNumMotion>();
  const model::TangentVector r = v - m.G.col(kYp) * yd_p - m.G.col(kYh) * yd_h;
  const Eigen::Matrix<double, kCols, kCols> N = A.transpose() * A;
  const Eigen::Matrix<double, kCols, 1> x = N.ldlt().solve(A.transpose() * r);
  VirtualVector yd;
  yd[kY0] = x[0];
  yd[kYp] = yd_p;
  yd[kYh] = yd_h;
  yd.tail<kNumMotion>() = x.tail<kNumMotion>();
  return yd;
}

VirtualVector weighted_virtual_velocity(const KinematicMapping& m, const model::TangentVector& v,
                                        const model::TangentVector& weights) {
  constexpr int kCols = kNumVirtual - 1;
  const Eigen::Matrix<double, model::kNv, kCols> A = m.G.rightCols<kCols>();
  const Eigen::Matrix<double, kCols, model::kNv> AtW = A.transpose() * weights.asDiagonal();
  const Eigen::Matrix<double, kCols, kCols> N = AtW * A;
  VirtualVector yd;
  yd[kY0] = 0.0;
  yd.tail<kCols>() = N.ldlt().solve(AtW * v);
  return yd;
}

VirtualVector virtual_velocity(const KinematicMapping& m, const model::TangentVector& v) {
  const VirtualMatrix N = m.G.transpose() * m.G;
  return N.ldlt().solve(m.G.transpose() * v);
}

}  // namespace hyq::balancer
