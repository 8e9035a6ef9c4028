#pragma once
// Gravity compensation with a set of stance feet (feedforward of the joint
// impedance; the balancer builds on it).
//
// Method: static equilibrium with contact forces at the stance feet,
//     g(q) = S^T tau + J_c(q)^T lambda,
// where g is the generalized gravity (RNEA, v = a = 0), J_c the stacked world
// linear Jacobians of the stance feet and lambda their ground reaction forces
// (world axes, acting on the robot). Its 6 floating-base rows say that the
// foot forces must carry the base's gravity wrench; they are written in world
// axes about the centroid p_ref of the stance feet:
//     sum_i lambda_i = F,   sum_i (p_i - p_ref) x lambda_i = N,
// with (F, N) = g's base rows mapped to world axes at p_ref. The forces are the
// minimum-norm least-squares solution (pseudo-inverse of the 6 x 3k wrench
// matrix A, via the eigen-decomposition of A A^T). With 3 or more
// non-collinear feet this is exact. With 2 feet it is exact only when the CoM
// lies over the support line; otherwise the part of the gravity moment about
// the support line cannot be carried and is left in `residual` (a pure moment
// along the line), while the forces still sum to m g. Then
//     tau = g_joints - J_c,joints^T lambda.
#include <Eigen/Core>

#include <array>

#include "hyq/model/data.hpp"
#include "hyq/model/model.hpp"
#include "hyq/model/types.hpp"

namespace hyq::model {

struct GravityCompensation {
  JointVector tau = JointVector::Zero();  ///< joint feedforward torques
  std::array<Eigen::Vector3d, kNumLegs> foot_force =
      zero_per_leg();                    ///< ground reaction on each foot, world; zero in swing
  Vector6d residual = Vector6d::Zero();  ///< unbalanced base wrench [force; moment about p_ref], world
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  ///< p_ref (centroid of the stance feet), world
  int num_stance = 0;
  bool balanced = false;  ///< residual negligible (<= 1e-9 m |g| (1 + scale))
};

/// Fills `out`; uses data (FK, foot Jacobians, g). With no stance foot,
/// tau = g_joints and residual = the whole gravity wrench.
void compute_gravity_compensation(const Model& model, Data& data, const ConfigVector& q, const StanceSet& stance,
                                  GravityCompensation& out);

}  // namespace hyq::model
