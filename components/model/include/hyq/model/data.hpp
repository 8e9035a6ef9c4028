#pragma once
// Preallocated workspace and results of the algorithms. Construct once per
// Model (this allocates); the algorithms never allocate afterwards.
// Members are outputs of the functions named in their comments; their values
// are valid after the last call that wrote them. World = inertial frame.
#include <Eigen/Core>

#include <array>
#include <vector>

#include "hyq/model/spatial.hpp"
#include "hyq/model/types.hpp"

namespace hyq::model {

class Model;

struct Data {
  explicit Data(const Model& model);

  // --- forward_kinematics (per body, index 0 = floating base) ---
  std::vector<SE3> liMi;       ///< pose of body i in its parent (base: in world)
  std::vector<SE3> oMi;        ///< pose of body i in world
  std::vector<SE3> oMf;        ///< pose of every frame in world (update_frame_placements)
  std::vector<Motion> v;       ///< spatial velocity of body i, body coordinates (FK with v)
  std::vector<Motion> a_bias;  ///< spatial acceleration for zero q-ddot, no gravity, body coordinates (FK with v)
  std::array<Eigen::Vector3d, kNumLegs> foot_pos_world;  ///< foot frame origin (sphere centre)
  std::array<Eigen::Vector3d, kNumLegs> foot_pos_base;   ///< same, in base coordinates

  // --- compute_foot_jacobians ---
  std::array<Matrix3Nv, kNumLegs> J_foot_world;  ///< d(foot_pos_world)/dt = J v
  std::array<Matrix3Nv, kNumLegs> J_foot_base;   ///< = R_base^T J_foot_world (foot velocity in base axes)
  std::array<Eigen::Vector3d, kNumLegs> foot_vel_world, foot_vel_base;  ///< J v (with v)
  std::array<Eigen::Vector3d, kNumLegs> foot_Jdot_v_world;              ///< (d/dt J_foot_world) v
  std::array<Eigen::Vector3d, kNumLegs> foot_Jdot_v_base;               ///< (d/dt J_foot_base) v

  // --- compute_center_of_mass ---
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();         ///< world
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();     ///< world (with v)
  Eigen::Vector3d com_Jdot_v = Eigen::Vector3d::Zero();  ///< world (with v)
  Matrix3Nv J_com;                                       ///< d(com)/dt = J_com v
  std::vector<double> subtree_mass;
  std::vector<Eigen::Vector3d> subtree_mc;  ///< mass-weighted CoM of each subtree, world

  // --- compute_momentum ---
  Force h_world = Force::Zero();  ///< spatial momentum of the robot about the world origin, world axes

  // --- dynamics ---
  std::vector<Motion> a;      ///< RNEA accelerations (gravity included, RBDA Table 5.1)
  std::vector<Force> f;       ///< RNEA body forces
  std::vector<Inertia> Ycrb;  ///< CRBA composite inertias, body coordinates
  MatrixNv M;                 ///< joint-space inertia matrix H (crba), full symmetric
  TangentVector tau;          ///< rnea output
  TangentVector nle;          ///< bias forces C(q,v) v + g(q) (non_linear_effects)
  TangentVector g;            ///< generalized gravity g(q) (compute_generalized_gravity)
  TangentVector ddq;          ///< forward_dynamics output
};

}  // namespace hyq::model
