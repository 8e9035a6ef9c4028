#pragma once
// The chart of the feet-fixed configurations around the support line (paper
// §IV-B, eq. 21): the support line of two stance feet, the virtual
// coordinates y of a configuration q, and q(y) by leg IK. Coordinates and
// signs: types.hpp. The kinematic mapping G_j, g_j that differentiates this
// chart is the balancer's (hyq/balancer/kinematic_mapping.hpp).
//
//   trunk origin   o = m_f + s a + l (cos y_p z_v - sin y_p n)
//   trunk rotation R = R_v Rx(y_p + y_h) Ry(pitch) Rz(yaw),   R_v = [a n z_v]
//   stance legs    IK of the fixed feet in base coordinates;  swing legs = y_m joints
//   y_0            translates the base along n with the joints unchanged.
#include <Eigen/Core>

#include "hyq/model/leg_ik.hpp"
#include "hyq/model/model.hpp"
#include "hyq/support_line/types.hpp"

namespace hyq::support_line {

/// The support line of the stance feet and the vbase frame (world).
struct SupportLine {
  bool valid = false;
  Eigen::Vector3d foot_front = Eigen::Vector3d::Zero();  ///< f1
  Eigen::Vector3d foot_hind = Eigen::Vector3d::Zero();   ///< f2
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();       ///< m_f = (f1 + f2) / 2, vbase origin
  Eigen::Vector3d a = Eigen::Vector3d::UnitX();          ///< unit(f1 - f2)
  Eigen::Vector3d n = Eigen::Vector3d::UnitY();          ///< unit(up x a), horizontal
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ();          ///< a x n
  Eigen::Matrix3d R_v = Eigen::Matrix3d::Identity();     ///< [a n z]: vbase -> world
  double length = 0.0;
};
/// up_world: unit vector against gravity.
SupportLine make_support_line(const Eigen::Vector3d& foot_front, const Eigen::Vector3d& foot_hind,
                              const Eigen::Vector3d& up_world = Eigen::Vector3d::UnitZ());

/// Chart coordinates y of configuration q (y_0 = 0): y_p = leg angle, y_h =
/// (torso angle) - y_p, s, l, pitch, yaw, swing joints. Equal to eqs. 3-4 of
/// hyq/balancer/virtual_states.hpp for the feet of `line`.
VirtualVector virtual_coordinates(const SupportLine& line, StancePair pair, const model::ConfigVector& q);
/// Trunk pose of the chart (base -> world).
void trunk_pose_from_virtual(const SupportLine& line, const VirtualVector& y, Eigen::Matrix3d& R, Eigen::Vector3d& o);

/// q(y), eq. 21: trunk pose of the chart, stance joints by leg IK of the fixed
/// feet p_fi(y) in base coordinates (branch of q_branch), swing joints from y.
/// Returns the first IK failure (Ok if none); q_out is filled in any case.
model::IkStatus configuration_from_virtual(const model::Model& model, const SupportLine& line, StancePair pair,
                                           const VirtualVector& y, const model::JointVector& q_branch,
                                           model::ConfigVector& q_out);

}  // namespace hyq::support_line
