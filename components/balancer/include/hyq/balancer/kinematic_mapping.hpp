#pragma once
// Kinematic mapping (paper §IV-B, eqs. 6-19): v = G_j y_dot, v_dot = G_j y_ddot + g_j
// with the two stance feet fixed, and the configuration-level map q(y) of
// eq. 21 (leg IK; hyq/support_line/chart.hpp). Coordinates and signs:
// hyq/support_line/types.hpp.
//
// The virtual coordinates are a chart of the feet-fixed configurations around
// the support line (vbase = [a n z_v] at the pivot m_f, see types.hpp):
//   trunk origin   o = m_f + s a + l (cos y_p z_v - sin y_p n)
//   trunk rotation R = R_v Rx(y_p + y_h) Ry(pitch) Rz(yaw),   R_v = [a n z_v]
//   stance legs    IK of the fixed feet in base coordinates;  swing legs = y_m joints
//   y_0            translates the base along n with the joints unchanged.
// Hence the columns of G_j (base twist in base coordinates; stance-leg rates
// q_dot_i = -J_i^-1 (v_o + omega x p_fi), eqs. 12-19 with G_f, G_a = J^-1):
//   0 (y_0)   base translation n, joints 0 (the feet move)
//   1 (y_p)   rigid rotation about the support line: omega = a, v_o = a x (o - m_f);
//             the stance joints do not move (G_j S_p = 0)
//   2 (y_h)   omega = a about the trunk origin (the hip axis || a)
//   3 (s)     v_o = a;   4 (l) v_o = unit leg vector (line -> trunk origin, _|_ a)
//   5 (pitch) omega = unit(z_t x a) (vtorso y); 6 (yaw) omega = z_t (trunk z)
//   7..12     unit swing-joint rates
// g_j (= G_dot y_dot): base rows from the chart's second derivatives,
//   o_ddot bias = 2 l_dot y_p_dot l_perp - l y_p_dot^2 l_hat,   l_perp = a x l_hat
//   omega_dot bias = psi_dot pitch_dot (a x y_1) + yaw_dot (a psi_dot + y_1 pitch_dot) x z_t
// (psi = y_p + y_h, y_1 = pitch axis), in base coordinates with -omega x v_o;
// stance rows from zero foot acceleration J_foot v_dot + J_foot_dot v = 0
// (eqs. 13, 17: g_f, g_a).
#include <Eigen/Core>

#include <array>

#include "hyq/balancer/types.hpp"
#include "hyq/model/data.hpp"
#include "hyq/model/leg_ik.hpp"
#include "hyq/model/model.hpp"
#include "hyq/support_line/chart.hpp"

namespace hyq::balancer {

using support_line::configuration_from_virtual;
using support_line::make_support_line;
using support_line::SupportLine;
using support_line::trunk_pose_from_virtual;
using support_line::virtual_coordinates;

enum class MappingStatus : int { Ok = 0, BadLine, TrunkOnLine, SingularStanceLeg };
const char* to_string(MappingStatus s);

struct KinematicMapping {
  MappingMatrix G = MappingMatrix::Zero();                ///< G_j (eq. 6; eqs. 10, 18)
  model::TangentVector g = model::TangentVector::Zero();  ///< g_j = G_dot y_dot (eq. 6; eqs. 11, 19)
  SupportLine line;
  StanceLegs legs{};
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< base -> world
  Eigen::Vector3d o = Eigen::Vector3d::Zero();      ///< base origin, world
  /// Stance feet (front, hind), base coordinates.
  std::array<Eigen::Vector3d, 2> p_f{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  /// Stance leg Jacobians (base coordinates) and G_a = J^-1 (eq. 16).
  std::array<Eigen::Matrix3d, 2> J{Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
  std::array<Eigen::Matrix3d, 2> J_inv{Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
  double min_inverse_condition = 0.0;                     ///< of the two stance leg Jacobians
  double l = 0.0;                                         ///< virtual leg length
  Eigen::Vector3d l_hat = Eigen::Vector3d::UnitZ();       ///< line -> trunk origin, world
  Eigen::Vector3d l_perp = Eigen::Vector3d::UnitY();      ///< a x l_hat
  Eigen::Vector3d pitch_axis = Eigen::Vector3d::UnitY();  ///< y_1 = unit(z_t x a), world
  Eigen::Vector3d trunk_z = Eigen::Vector3d::UnitZ();     ///< z_t, world
};

/// G_j from the placements and foot Jacobians in `data` (forward_kinematics(q) +
/// foot_jacobians_from_kinematics). Stance legs with an inverse condition number
/// below min_inverse_condition are refused (no inversion).
MappingStatus compute_mapping(const model::Data& data, const SupportLine& line, StancePair pair,
                              double min_inverse_condition, KinematicMapping& m);

/// g_j for the feet-fixed velocity v = G_j yd. `data` must hold the kinematics
/// of (q, v) with foot J_dot v (e.g. compute_all_terms(q, G_j yd)). yd_0 is ignored.
void compute_mapping_bias(const model::Data& data, const VirtualVector& yd, KinematicMapping& m);

/// y_dot of a measured v: y_p_dot and y_h_dot given (eqs. 2, 5), y_0_dot and
/// y_m_dot by least squares of v - G_p yd_p - G_h yd_h on the other columns
/// (exact when v keeps the stance feet fixed). No allocation.
VirtualVector decompose_velocity(const KinematicMapping& m, const model::TangentVector& v, double yd_p, double yd_h);
/// y_dot of a measured v by WEIGHTED least squares on the feet-fixed columns
/// 1..12 (y_0_dot = 0): min sum_i w_i (v_i - (G_j y_dot)_i)^2, w_i = 1/sigma_i^2.
/// With the estimator's base twist more precise than the encoder rates, the
/// trunk motion then comes from the base twist and the stance joint rates
/// from the feet-fixed constraint. Exact (weights irrelevant) when v keeps
/// the stance feet fixed. No allocation.
VirtualVector weighted_virtual_velocity(const KinematicMapping& m, const model::TangentVector& v,
                                        const model::TangentVector& weights);
/// All 13 components by least squares of v = G_j yd.
VirtualVector virtual_velocity(const KinematicMapping& m, const model::TangentVector& v);

}  // namespace hyq::balancer
