#pragma once
// Dynamics of the floating-base robot:  M(q) v_dot + C(q, v) v + g(q) = tau,
// tau = [base generalized force (zero in free flight); 12 joint torques] (see
// types.hpp for the layout). Joint damping/friction of the URDF is not part of
// these terms. No allocation.
#include "hyq/model/data.hpp"
#include "hyq/model/model.hpp"
#include "hyq/model/types.hpp"

namespace hyq::model {

/// Joint-space inertia matrix, composite-rigid-body algorithm (RBDA Table 6.2,
/// floating base as in RBDA sec. 9.3): FK + data.M (full symmetric 18x18).
const MatrixNv& crba(const Model& model, Data& data, const ConfigVector& q);
/// Inverse dynamics, recursive Newton-Euler (RBDA Table 5.1, gravity as a
/// fictitious base acceleration): FK + data.tau = M a + C v + g.
const TangentVector& rnea(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                          const TangentVector& a);
/// Bias forces C(q, v) v + g(q) (RNEA with a = 0): data.nle.
const TangentVector& non_linear_effects(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);
/// Generalized gravity g(q) (RNEA with v = a = 0): data.g. Its joint part is
/// the gravity-only joint torques (with no contact), its base part the wrench
/// that would hold the base against gravity.
const TangentVector& compute_generalized_gravity(const Model& model, Data& data, const ConfigVector& q);
/// Joint torques of g(q) (the last 12 rows).
JointVector joint_gravity_torques(const Model& model, Data& data, const ConfigVector& q);
/// Forward dynamics: solves M v_dot = tau - C v - g with a Cholesky (LLT)
/// factorization of M: data.ddq.
const TangentVector& forward_dynamics(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                                      const TangentVector& tau);

/// Everything a controller tick needs from one FK pass: placements,
/// velocities, M, nle, g, foot Jacobians with J-dot v, CoM with Jacobian and
/// J-dot v, spatial momentum.
void compute_all_terms(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);

/// The same passes, from the kinematics already in data (for composition).
void crba_from_kinematics(const Model& model, Data& data);
void rnea_from_kinematics(const Model& model, Data& data, const TangentVector& v, const TangentVector& a,
                          TangentVector& tau_out);
void gravity_from_kinematics(const Model& model, Data& data);

/// 1/2 v^T M v (FK(q, v) + sum over bodies).
double kinetic_energy(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v);
/// -m g . com (zero at com = 0).
double potential_energy(const Model& model, Data& data, const ConfigVector& q);

}  // namespace hyq::model
