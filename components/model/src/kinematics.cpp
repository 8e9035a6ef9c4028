// Forward kinematics, Jacobians, centre of mass, momentum.
#include "hyq/model/kinematics.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "detail.hpp"

namespace hyq::model {

void forward_kinematics(const Model& model, Data& data, const ConfigVector& q) {
  detail::placements(model, data, q);
  detail::feet_positions(model, data);
}

void forward_kinematics(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  forward_kinematics(model, data, q);
  // Velocity and bias-acceleration propagation (RBDA Table 5.1, first loop
  // with q-ddot = 0, no gravity): v_i = iXp v_p + S qd, a_i = iXp a_p + v_i x S qd.
  data.v[0] = Motion{v.head<3>(), v.segment<3>(3)};
  data.a_bias[0] = Motion::Zero();
  const int nb = model.num_bodies();
  for (int i = 1; i < nb; ++i) {
    const Model::Body& b = model.body(i);
    const SE3& l = data.liMi[static_cast<size_t>(i)];
    const Eigen::Vector3d wj = b.axis * v[v_index_of_joint(b.joint)];
    Motion vi = l.act_inv(data.v[static_cast<size_t>(b.parent)]);
    vi.ang += wj;
    Motion ai = l.act_inv(data.a_bias[static_cast<size_t>(b.parent)]);
    // v_i x (0, wj) = (v_lin x wj, w x wj)
    ai.lin += vi.lin.cross(wj);
    ai.ang += vi.ang.cross(wj);
    data.v[static_cast<size_t>(i)] = vi;
    data.a_bias[static_cast<size_t>(i)] = ai;
  }
}

void update_frame_placements(const Model& model, Data& data) {
  const auto& frames = model.frames();
  for (size_t f = 0; f < frames.size(); ++f)
    data.oMf[f] = data.oMi[static_cast<size_t>(frames[f].body)] * frames[f].placement;
}

void foot_jacobians_from_kinematics(const Model& model, Data& data, bool with_velocity) {
  // Linear Jacobian of a point on body b: columns w_k x (p - o_k) over the
  // joints k supporting b; base columns [R0, -[p - p0]x R0] (body-frame twist).
  const SE3& base = data.oMi[0];
  for (Leg leg : kAllLegs) {
    const int k = leg_index(leg);
    const Model::LegGeometry& g = model.leg(leg);
    const Eigen::Vector3d& p = data.foot_pos_world[k];
    const Eigen::Vector3d& pb = data.foot_pos_base[k];
    Matrix3Nv& Jw = data.J_foot_world[k];
    Matrix3Nv& Jb = data.J_foot_base[k];
    Jw.setZero();
    Jb.setZero();
    Jw.leftCols<3>() = base.R;
    Jw.middleCols<3>(3).noalias() = -skew(p - base.p) * base.R;
    Jb.leftCols<3>().setIdentity();
    Jb.middleCols<3>(3) = -skew(pb);
    for (int i = g.kfe_body; i > 0; i = model.body(i).parent) {
      const Model::Body& b = model.body(i);
      const SE3& o = data.oMi[static_cast<size_t>(i)];
      const Eigen::Vector3d w = o.R * b.axis;
      const int col = v_index_of_joint(b.joint);
      Jw.col(col) = w.cross(p - o.p);
      Jb.col(col).noalias() = base.R.transpose() * Jw.col(col);
    }
    if (with_velocity) {
      // Classical acceleration of the foot point r on body b for q-ddot = 0:
      // R_b (a_lin + alpha x r + w x (v_lin + w x r)).
      const Motion& vb = data.v[static_cast<size_t>(g.kfe_body)];
      const Motion& ab = data.a_bias[static_cast<size_t>(g.kfe_body)];
      const Eigen::Matrix3d& Rb = data.oMi[static_cast<size_t>(g.kfe_body)].R;
      const Eigen::Vector3d vp = vb.lin + vb.ang.cross(g.foot);
      const Eigen::Vector3d acc = ab.lin + ab.ang.cross(g.foot) + vb.ang.cross(vp);
      data.foot_vel_world[k].noalias() = Rb * vp;
      data.foot_Jdot_v_world[k].noalias() = Rb * acc;
      data.foot_vel_base[k].noalias() = base.R.transpose() * data.foot_vel_world[k];
      // d/dt (R0^T J) v = R0^T (Jdot v) - w0 x (R0^T J v)
      data.foot_Jdot_v_base[k].noalias() = base.R.transpose() * data.foot_Jdot_v_world[k];
      data.foot_Jdot_v_base[k] -= data.v[0].ang.cross(data.foot_vel_base[k]);
    }
  }
}

void compute_foot_jacobians(const Model& model, Data& data, const ConfigVector& q) {
  forward_kinematics(model, data, q);
  foot_jacobians_from_kinematics(model, data, false);
}

void compute_foot_jacobians(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  forward_kinematics(model, data, q, v);
  foot_jacobians_from_kinematics(model, data, true);
}

void compute_condition_measures(LegJacobian& lj) {
  // Singular values from the eigenvalues of J^T J (closed form for 3x3).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(lj.J.transpose() * lj.J, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0);  // ascending
  lj.inverse_condition = ev[2] > 0.0 ? std::sqrt(ev[0] / ev[2]) : 0.0;
  lj.manipulability = std::abs(lj.J.determinant());
}

LegJacobian leg_jacobian(const Data& data, Leg leg) {
  LegJacobian lj;
  lj.J = data.J_foot_base[leg_index(leg)].middleCols<3>(v_index_of_joint(joint_index(leg, LegJoint::HAA)));
  compute_condition_measures(lj);
  return lj;
}

namespace {
/// Poses of the leg's three joint frames in the base frame, and the foot.
inline void leg_chain(const Model& model, Leg leg, const Eigen::Vector3d& q_leg, SE3 (&T)[3], Eigen::Vector3d& foot) {
  const Model::LegGeometry& g = model.leg(leg);
  const int bodies[3] = {g.haa_body, g.hfe_body, g.kfe_body};
  for (int k = 0; k < 3; ++k) {
    const Model::Body& b = model.body(bodies[k]);
    SE3 l;
    detail::joint_rotation(b, q_leg[k], l.R);
    l.p = b.joint_placement.p;
    T[k] = k == 0 ? l : T[k - 1] * l;
  }
  foot = T[2].act(g.foot);
}
}  // namespace

Eigen::Vector3d leg_forward_kinematics(const Model& model, Leg leg, const Eigen::Vector3d& q_leg) {
  SE3 T[3];
  Eigen::Vector3d foot;
  leg_chain(model, leg, q_leg, T, foot);
  return foot;
}

LegJacobian leg_jacobian(const Model& model, Leg leg, const Eigen::Vector3d& q_leg) {
  SE3 T[3];
  Eigen::Vector3d foot;
  leg_chain(model, leg, q_leg, T, foot);
  const Model::LegGeometry& g = model.leg(leg);
  const int bodies[3] = {g.haa_body, g.hfe_body, g.kfe_body};
  LegJacobian lj;
  for (int k = 0; k < 3; ++k) lj.J.col(k) = (T[k].R * model.body(bodies[k]).axis).cross(foot - T[k].p);
  compute_condition_measures(lj);
  return lj;
}

void center_of_mass_from_kinematics(const Model& model, Data& data, bool with_velocity) {
  const int nb = model.num_bodies();
  for (int i = 0; i < nb; ++i) {
    const Inertia& I = model.body(i).inertia;
    const SE3& o = data.oMi[static_cast<size_t>(i)];
    data.subtree_mass[static_cast<size_t>(i)] = I.m;
    data.subtree_mc[static_cast<size_t>(i)] = o.R * I.h + I.m * o.p;  // m * (world CoM)
  }
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.body(i).parent;
    data.subtree_mass[static_cast<size_t>(p)] += data.subtree_mass[static_cast<size_t>(i)];
    data.subtree_mc[static_cast<size_t>(p)] += data.subtree_mc[static_cast<size_t>(i)];
  }
  const double M = data.subtree_mass[0];
  data.mass = M;
  data.com = data.subtree_mc[0] / M;
  // CoM Jacobian: joint k moves its subtree: (m_sub/M) w_k x (c_sub - o_k).
  const SE3& base = data.oMi[0];
  data.J_com.leftCols<3>() = base.R;
  data.J_com.middleCols<3>(3).noalias() = -skew(data.com - base.p) * base.R;
  for (int i = 1; i < nb; ++i) {
    const Model::Body& b = model.body(i);
    const SE3& o = data.oMi[static_cast<size_t>(i)];
    const Eigen::Vector3d w = o.R * b.axis;
    data.J_com.col(v_index_of_joint(b.joint)) =
        w.cross(data.subtree_mc[static_cast<size_t>(i)] - data.subtree_mass[static_cast<size_t>(i)] * o.p) / M;
  }
  if (with_velocity) {
    Eigen::Vector3d vel = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();
    for (int i = 0; i < nb; ++i) {
      const Inertia& I = model.body(i).inertia;
      if (I.m <= 0.0) continue;
      const Eigen::Vector3d c = I.h / I.m;
      const Motion& vi = data.v[static_cast<size_t>(i)];
      const Motion& ai = data.a_bias[static_cast<size_t>(i)];
      const Eigen::Vector3d vc = vi.lin + vi.ang.cross(c);
      const Eigen::Vector3d ac = ai.lin + ai.ang.cross(c) + vi.ang.cross(vc);
      const Eigen::Matrix3d& R = data.oMi[static_cast<size_t>(i)].R;
      vel.noalias() += I.m * (R * vc);
      acc.noalias() += I.m * (R * ac);
    }
    data.com_vel = vel / M;
    data.com_Jdot_v = acc / M;
  }
}

void compute_center_of_mass(const Model& model, Data& data, const ConfigVector& q) {
  forward_kinematics(model, data, q);
  center_of_mass_from_kinematics(model, data, false);
}

void compute_center_of_mass(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  forward_kinematics(model, data, q, v);
  center_of_mass_from_kinematics(model, data, true);
}

void momentum_from_kinematics(const Model& model, Data& data) {
  // h = sum_i  oXi* (I_i v_i)   (spatial momentum about the world origin)
  Force h = Force::Zero();
  const int nb = model.num_bodies();
  for (int i = 0; i < nb; ++i)
    h += data.oMi[static_cast<size_t>(i)].act(model.body(i).inertia * data.v[static_cast<size_t>(i)]);
  data.h_world = h;
}

void compute_momentum(const Model& model, Data& data, const ConfigVector& q, const TangentVector& v) {
  forward_kinematics(model, data, q, v);
  momentum_from_kinematics(model, data);
}

SpatialMomentum momentum_about_point(const Data& data, const Eigen::Vector3d& point_world) {
  SpatialMomentum m;
  m.linear = data.h_world.lin;
  m.angular = data.h_world.ang - point_world.cross(data.h_world.lin);
  return m;
}

SpatialMomentum centroidal_momentum(const Data& data) { return momentum_about_point(data, data.com); }

double angular_momentum_about_axis(const Data& data, const Eigen::Vector3d& point_world,
                                   const Eigen::Vector3d& direction_world) {
  return direction_world.normalized().dot(momentum_about_point(data, point_world).angular);
}

}  // namespace hyq::model
