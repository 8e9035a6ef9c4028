// CRBA, RNEA, gravity, forward dynamics, energies.
#include "hyq/model/dynamics.hpp"

#include <Eigen/Cholesky>

#include "detail.hpp"
#include "hyq/model/kinematics.hpp"

namespace hyq::model {

void rnea_from_kinematics(const Model& model, Data& data, const TangentVector& v, const TangentVector& a,
                          TangentVector& tau) {
  // RNEA (RBDA Table 5.1) in body coordinates; gravity enters as the
  // fictitious base acceleration -g (RBDA sec. 5.3). The base is a 6-dof
  // joint with S = identity, so its "torque" is the body-0 force.
  const SE3& base = data.oMi[0];
  const Inertia& I0 = model.body(0).inertia;
  data.v[0] = Motion{v.head<3>(), v.segment<3>(3)};
  data.a[0] = Motion{a.head<3>() - base.R.transpose() * model.gravity(), a.segment<3>(3)};
  data.f[0] = I0 * data.a[0] + data.v[0].cross_force(I0 * data.v[0]);
  const int nb = model.num_bodies();
  for (int i = 1; i < nb; ++i) {
    const Model::Body& b = model.body(i);
    const size_t si = static_cast<size_t>(i), sp = static_cast<size_t>(b.parent);
    const SE3& l = data.liMi[si];
    const int iv = v_index_of_joint(b.joint);
    const Eigen::Vector3d wj = b.axis * v[iv];
    Motion vi = l.act_inv(data.v[sp]);
    vi.ang += wj;
    Motion ai = l.act_inv(data.a[sp]);
    ai.ang += b.axis * a[iv];
    ai.lin += vi.lin.cross(wj);
    ai.ang += vi.ang.cross(wj);
    data.v[si] = vi;
    data.a[si] = ai;
    const Force hi = b.inertia * vi;
    data.f[si] = b.inertia * ai + vi.cross_force(hi);
  }
  for (int i = nb - 1; i > 0; --i) {
    const Model::Body& b = model.body(i);
    const size_t si = static_cast<size_t>(i);
    tau[v_index_of_joint(b.joint)] = b.axis.dot(data.f[si].ang);
    data.f[static_cast<size_t>(b.parent)] += data.liMi[si].act(data.f[si]);
  }
  tau.head<3>() = data.f[0].lin;
  tau.segment<3>(3) = data.f[0].ang;
}

void gravity_from_kinematics(const Model& model, Data& data) {
  // RNEA with v = a = 0: a_i = iXp a_p, f_i = I_i a_i.
  const SE3& base = data.oMi[0];
  data.a[0] = Motion{-(base.R.transpose() * model.gravity()), Eigen::Vector3d::Zero()};
  data.f[0] = model.body(0).inertia * data.a[0];
  const int nb = model.num_bodies();
  for (int i = 1; i < nb; ++i) {
    const Model::Body& b = model.body(i);
    const size_t si = static_cast<size_t>(i);
    data.a[si] = data.liMi[si].act_inv(data.a[static_cast<size_t>(b.parent)]);
    data.f[si] = b.inertia * data.a[si];
  }
  for (int i = nb - 1; i > 0; --i) {
    const Model::Body& b = model.body(i);
    const size_t si = static_cast<size_t>(i);
    data.g[v_index_of_joint(b.joint)] = b.axis.dot(data.f[si].ang);
    data.f[static_cast<size_t>(b.parent)] += data.liMi[si].act(data.f[si]);
  }
  data.g.head<3>() = data.f[0].lin;
  data.g.segment<3>(3) = data.f[0].ang;
}

void crba_from_kinematics(const Model& model, Data& data) {
  // Composite-rigid-body algorithm (RBDA Table 6.2; floating base, sec. 9.3):
  // Ic_i = I_i + sum children; F = Ic_i S_i carried up the chain gives the
  // column of M; the base block is Ic_0 itself.
  const int nb = model.num_bodies();
  for (int i = 0; i < nb; ++i) data.Ycrb[static_cast<size_t>(i)] = model.body(i).inertia;
  for (int i = nb - 1; i > 0; --i)
    data.Ycrb[static_cast<size_t>(model.body(i).parent)] +=
        data.Ycrb[static_cast<size_t>(i)].transformed_by(data.liMi[static_cast<size_t>(i)]);
  MatrixNv& M = data.M;
  M.setZero();
  M.topLeftCorner<6, 6>() = data.Ycrb[0].matrix();
  for (int i = 1; i < nb; ++i) {
    const Model::Body& b = model.body(i);
    const Inertia& Y = data.Ycrb[static_cast<size_t>(i)];
    const int ci = v_index_of_joint(b.joint);
    // F = Ic (0, a) = (a x h, Ibar a)
    Force F{b.axis.cross(Y.h), Y.Ibar * b.axis};
    M(ci, ci) = b.axis.dot(F.ang);
    int j = i;
    while (true) {
      F = data.liMi[static_cast<size_t>(j)].act(F);
      j = model.body(j).parent;
      if (j == 0) {
        M.block<3, 1>(0, ci) = F.lin;
        M.block<3, 1>(3, ci) = F.ang;
        M.block<1, 3>(ci, 0) = F.lin.transpose();
        M.block<1, 3>(ci, 3) = F.ang.transpose();
        break;
      }
      const Model::Body& bj = model.body(j);
      const int cj = v_index_of_joint(bj.joint);
      M(cj, ci) = M(ci, cj) = bj.axis.dot(F.ang);
    }
  }
}

const MatrixNv& crba(const Model& model, Data& data, const ConfigVector& q) {
  detail::placements(model, data, q);
  crba_from_kinematics(model, data);
  return data.M;
}

const TangentVector& rnea(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                          const TangentVector& a) {
  detail::placements(model, data, q);
  rnea_from_kinematics(model, data, v, a, data.tau);
  return data.tau;
}

const TangentVector& non_linear_effects(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  detail::placements(model, data, q);
  rnea_from_kinematics(model, data, v, TangentVector::Zero(), data.nle);
  return data.nle;
}

const TangentVector& compute_generalized_gravity(const Model& model, Data& data, const ConfigVector& q) {
  detail::placements(model, data, q);
  gravity_from_kinematics(model, data);
  return data.g;
}

JointVector joint_gravity_torques(const Model& model, Data& data, const ConfigVector& q) {
  return compute_generalized_gravity(model, data, q).tail<kNumJoints>();
}

const TangentVector& forward_dynamics(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v,
                                      const TangentVector& tau) {
  detail::placements(model, data, q);
  crba_from_kinematics(model, data);
  rnea_from_kinematics(model, data, v, TangentVector::Zero(), data.nle);
  const Eigen::LLT<MatrixNv> llt(data.M);  // fixed size: on the stack
  data.ddq = llt.solve(tau - data.nle);
  return data.ddq;
}

void compute_all_terms(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  forward_kinematics(model, data, q, v);
  foot_jacobians_from_kinematics(model, data, true);
  center_of_mass_from_kinematics(model, data, true);
  momentum_from_kinematics(model, data);
  crba_from_kinematics(model, data);
  rnea_from_kinematics(model, data, v, TangentVector::Zero(), data.nle);
  gravity_from_kinematics(model, data);
}

double kinetic_energy(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  forward_kinematics(model, data, q, v);
  double T = 0.0;
  for (int i = 0; i < model.num_bodies(); ++i) {
    const Motion& vi = data.v[static_cast<size_t>(i)];
    T += vi.dot(model.body(i).inertia * vi);
  }
  return 0.5 * T;
}

double potential_energy(const Model& model, Data& data, const ConfigVector& q) {
  compute_center_of_mass(model, data, q);
  return -data.mass * model.gravity().dot(data.com);
}

}  // namespace hyq::model
