#pragma once
// Internal helpers shared by the algorithm sources.
#include <cmath>

#include "hyq/model/data.hpp"
#include "hyq/model/model.hpp"

namespace hyq::model::detail {

/// R = P * Rot(axis, angle) for a revolute joint with placement rotation P.
inline void joint_rotation(const Model::Body& b, double angle, Eigen::Matrix3d& R) {
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Matrix3d& P = b.joint_placement.R;
  if (b.axis_is_z) {
    R.col(0) = c * P.col(0) + s * P.col(1);
    R.col(1) = c * P.col(1) - s * P.col(0);
    R.col(2) = P.col(2);
  } else {
    // Rodrigues: Rot = c I + s [a]x + (1 - c) a a^T
    const Eigen::Vector3d& a = b.axis;
    Eigen::Matrix3d Rot = (1.0 - c) * a * a.transpose();
    Rot.diagonal().array() += c;
    Rot(0, 1) -= s * a.z();
    Rot(1, 0) += s * a.z();
    Rot(0, 2) += s * a.y();
    Rot(2, 0) -= s * a.y();
    Rot(1, 2) -= s * a.x();
    Rot(2, 1) += s * a.x();
    R.noalias() = P * Rot;
  }
}

/// Placements liMi, oMi from q (base pose from the normalized quaternion).
inline void placements(const Model& model, Data& data, const ConfigVector& q) {
  const Eigen::Quaterniond quat = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  data.oMi[0].R = quat.toRotationMatrix();
  data.oMi[0].p = q.head<3>();
  data.liMi[0] = data.oMi[0];
  const int nb = model.num_bodies();
  for (int i = 1; i < nb; ++i) {
    const Model::Body& b = model.body(i);
    SE3& l = data.liMi[static_cast<size_t>(i)];
    joint_rotation(b, q[q_index_of_joint(b.joint)], l.R);
    l.p = b.joint_placement.p;
    const SE3& op = data.oMi[static_cast<size_t>(b.parent)];
    SE3& o = data.oMi[static_cast<size_t>(i)];
    o.R.noalias() = op.R * l.R;
    o.p = op.p;
    o.p.noalias() += op.R * l.p;
  }
}

inline void feet_positions(const Model& model, Data& data) {
  const SE3& base = data.oMi[0];
  for (Leg leg : kAllLegs) {
    const int k = leg_index(leg);
    const Model::LegGeometry& g = model.leg(leg);
    const SE3& o = data.oMi[static_cast<size_t>(g.kfe_body)];
    data.foot_pos_world[k] = o.act(g.foot);
    data.foot_pos_base[k] = base.act_inv(data.foot_pos_world[k]);
  }
}

}  // namespace hyq::model::detail
