#pragma once
// Sizes, fixed-size Eigen types and index conventions of the HyQ model.
//
// Generalized coordinates (nq = 19):
//   q = [ p (3)      base (root link) origin in world,
//         quat (4)   base orientation, unit quaternion in the order w, x, y, z
//                    (rotation from base to world: x_world = R(quat) x_base + p),
//         joints(12) lf_haa, lf_hfe, lf_kfe, rf_*, lh_*, rh_* ]
// Generalized velocities (nv = 18):
//   v = [ v_lin (3)  velocity of the base origin, in BASE coordinates (R^T p_dot),
//         omega (3)  base angular velocity, in BASE coordinates (R^T R_dot = [omega]x),
//         joint rates (12), same order ]
// i.e. the base part of v is the base's spatial velocity in body coordinates
// (Featherstone floating base), ordered [linear; angular]. The time derivative of
// v (the "acceleration" a or q-double-dot) is the derivative of these coordinates.
// Generalized forces have the same layout: [force on base (base coords);
// moment about the base origin (base coords); 12 joint torques].
#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace hyq::model {

inline constexpr int kNumLegs = 4;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kNumJoints = 12;
inline constexpr int kNq = 19;
inline constexpr int kNv = 18;
inline constexpr int kNumBodies = 13;  // floating base + 12 leg links

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using ConfigVector = Eigen::Matrix<double, kNq, 1>;
using TangentVector = Eigen::Matrix<double, kNv, 1>;
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;
using MatrixNv = Eigen::Matrix<double, kNv, kNv>;
using Matrix3Nv = Eigen::Matrix<double, 3, kNv>;
/// Position + roll/pitch/yaw + 12 joints: the minimal form used by the CLI.
using RpyConfigVector = Eigen::Matrix<double, 18, 1>;

/// Legs in the project's order (joint order lf, rf, lh, rh everywhere).
enum class Leg : int { LF = 0, RF = 1, LH = 2, RH = 3 };
inline constexpr std::array<Leg, kNumLegs> kAllLegs{Leg::LF, Leg::RF, Leg::LH, Leg::RH};
/// Which feet are in stance, indexed by Leg.
using StanceSet = std::array<bool, kNumLegs>;

/// One vector per leg, all zero (a default-constructed Eigen vector is
/// left uninitialised).
inline std::array<Eigen::Vector3d, kNumLegs> zero_per_leg() {
  std::array<Eigen::Vector3d, kNumLegs> v;
  for (Eigen::Vector3d& x : v) x.setZero();
  return v;
}

/// Joint within a leg.
enum class LegJoint : int { HAA = 0, HFE = 1, KFE = 2 };

/// "lf", "rf", "lh", "rh".
const char* leg_name(Leg leg);
/// "haa", "hfe", "kfe".
const char* leg_joint_name(LegJoint joint);
/// Joint j (0..11) of the joint vector as "lf_haa", ... "rh_kfe".
std::string short_joint_name(int j);
/// The URDF's names in the project's order: "lf_haa_joint", ... "rh_kfe_joint"
/// (the joint vector), and "lf_foot", ... "rh_foot" (the legs).
std::vector<std::string> urdf_joint_names();
std::vector<std::string> foot_link_names();

/// Index 0..11 of a joint in the joint vector.
constexpr int joint_index(Leg leg, LegJoint j) { return kJointsPerLeg * static_cast<int>(leg) + static_cast<int>(j); }
/// Index of joint j (0..11) in q and in v.
constexpr int q_index_of_joint(int j) { return 7 + j; }
constexpr int v_index_of_joint(int j) { return 6 + j; }
constexpr int leg_index(Leg leg) { return static_cast<int>(leg); }

}  // namespace hyq::model
