#pragma once
// Kinematics: forward kinematics, foot and CoM Jacobians with their J-dot v
// terms, leg Jacobians, spatial and angular momentum. All world quantities are
// in the inertial frame; "base" quantities are in base (body 0) coordinates.
// No allocation.
#include <Eigen/Core>

#include "hyq/model/data.hpp"
#include "hyq/model/model.hpp"
#include "hyq/model/types.hpp"

namespace hyq::model {

/// Forward position kinematics: data.liMi, data.oMi, data.foot_pos_world/base.
void forward_kinematics(const Model& model, Data& data, const ConfigVector& q);
/// Also body velocities data.v and bias accelerations data.a_bias (q-ddot = 0).
void forward_kinematics(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);
/// data.oMf for every frame (after forward_kinematics).
void update_frame_placements(const Model& model, Data& data);

/// Foot (sphere centre) linear Jacobians, world and base coordinates, 3 x 18:
/// FK + data.J_foot_world, data.J_foot_base.
void compute_foot_jacobians(const Model& model, Data& data, const ConfigVector& q);
/// Also data.foot_vel_* and the drift terms data.foot_Jdot_v_world/base.
void compute_foot_jacobians(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);
/// Jacobians only, from the placements (and, with_velocity, the velocities)
/// already in data (after forward_kinematics).
void foot_jacobians_from_kinematics(const Model& model, Data& data, bool with_velocity);

/// 3x3 leg Jacobian: foot position in the base frame wrt the leg's (haa, hfe, kfe).
struct LegJacobian {
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  double inverse_condition = 0.0;  ///< sigma_min / sigma_max in [0, 1]; 0 = singular
  double manipulability = 0.0;     ///< |det J| = product of singular values
};
/// From data.J_foot_base (after compute_foot_jacobians).
LegJacobian leg_jacobian(const Data& data, Leg leg);
/// Directly from the leg's three joint angles (base independent).
LegJacobian leg_jacobian(const Model& model, Leg leg, const Eigen::Vector3d& q_leg);
/// Foot position in the base frame from the leg's three joint angles.
Eigen::Vector3d leg_forward_kinematics(const Model& model, Leg leg, const Eigen::Vector3d& q_leg);
/// Condition measures of any 3x3 Jacobian (fills inverse_condition, manipulability).
void compute_condition_measures(LegJacobian& lj);

/// Centre of mass (world): FK + data.com, data.J_com (3 x 18), data.mass.
void compute_center_of_mass(const Model& model, Data& data, const ConfigVector& q);
/// Also data.com_vel and data.com_Jdot_v.
void compute_center_of_mass(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);
/// From the kinematics already in data.
void center_of_mass_from_kinematics(const Model& model, Data& data, bool with_velocity);

/// Spatial momentum of the whole robot: FK(q, v) + data.h_world (about the world origin).
void compute_momentum(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);
void momentum_from_kinematics(const Model& model, Data& data);

/// Spatial momentum about a point: linear momentum and angular momentum about
/// that point, both in world axes.
struct SpatialMomentum {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();
};
/// From data.h_world (after compute_momentum): about a point given in world.
SpatialMomentum momentum_about_point(const Data& data, const Eigen::Vector3d& point_world);
/// Centroidal momentum: about data.com (needs compute_center_of_mass too).
SpatialMomentum centroidal_momentum(const Data& data);
/// Angular momentum about the axis through point_world with direction
/// (normalized here), e.g. the support line between two feet: u . L_point.
double angular_momentum_about_axis(const Data& data, const Eigen::Vector3d& point_world,
                                   const Eigen::Vector3d& direction_world);

}  // namespace hyq::model
