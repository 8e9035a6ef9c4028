#pragma once
// Analytic inverse kinematics of one HyQ leg: foot position in the base frame
// -> (haa, hfe, kfe). The geometry (joint origins, foot offset) is read from
// the Model (Model::LegGeometry), not hard-coded.
//
// Derivation (frames of the URDF, every joint about its local z):
//  1. In the HAA joint frame the foot is t = Rz(q_haa) u, where u (the foot in
//     the hip frame) has a constant component d along the HFE axis e2 (the
//     HFE/KFE plane is perpendicular to it). So u_xy = d e2 + s e3 with
//     s = +-sqrt(|t_xy|^2 - d^2), e3 = z x e2, and q_haa = atan2(t_xy) -
//     atan2(u_xy); the candidate within the limits nearest the current q_haa
//     is taken (the other one points the leg upwards).
//  2. In the upper-leg frame at q_hfe = 0 the foot is s = Rz(q_hfe) w(q_kfe),
//     w = p_kfe + Rz(q_kfe) p_foot (planar 2R): the law of cosines gives
//     cos(q_kfe + offsets) = (|s_xy|^2 - L1^2 - L2^2) / (2 L1 L2); the knee
//     branch (sign) is the one of the current knee (front knees bend one way,
//     hind the other, as the URDF limits say).
//  3. q_hfe = atan2(s_xy) - atan2(w_xy(q_kfe)).
// Unreachable targets and solutions outside the joint limits are errors.
#include <Eigen/Core>

#include <string>

#include "hyq/model/model.hpp"
#include "hyq/model/types.hpp"

namespace hyq::model {

enum class IkStatus : int {
  Ok = 0,
  Unreachable,   ///< too far, too close, or on the HAA axis
  OutOfLimits,   ///< the geometric solution violates a joint limit (see joint)
  NotSupported,  ///< the leg's geometry does not fit the analytic solution
  InvalidInput,  ///< NaN/Inf target
};

struct LegIkResult {
  IkStatus status = IkStatus::InvalidInput;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< (haa, hfe, kfe); the closest solution found when not Ok
  int joint = -1;  ///< for OutOfLimits: the offending joint in the leg (0 haa, 1 hfe, 2 kfe)
  bool ok() const { return status == IkStatus::Ok; }
  /// Static one-line description of the status.
  const char* message() const;
};

const char* to_string(IkStatus status);
/// Human-readable message with details (allocates; not for the hot path).
std::string describe(const Model& model, Leg leg, const LegIkResult& result);

/// IK with the branch (haa candidate, knee sign) of the current leg angles.
LegIkResult leg_inverse_kinematics(const Model& model, Leg leg, const Eigen::Vector3d& foot_base,
                                   const Eigen::Vector3d& q_current);
/// IK with the branch given by the middle of the joint limits.
LegIkResult leg_inverse_kinematics(const Model& model, Leg leg, const Eigen::Vector3d& foot_base);

}  // namespace hyq::model
