// The chart q(y) of the support line and its inverse (derivation in chart.hpp).
#include "hyq/support_line/chart.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "hyq/model/configuration.hpp"

namespace hyq::support_line {

namespace {

constexpr double kPi = 3.14159265358979323846;

inline double wrap_angle(double x) { return (x > kPi || x <= -kPi) ? std::remainder(x, 2.0 * kPi) : x; }

inline Eigen::Matrix3d rot_x(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_y(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_z(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

inline int first_joint_of(model::Leg leg) { return model::joint_index(leg, model::LegJoint::HAA); }

}  // namespace

SupportLine make_support_line(const Eigen::Vector3d& foot_front, const Eigen::Vector3d& foot_hind,
                              const Eigen::Vector3d& up_world) {
  SupportLine l;
  l.foot_front = foot_front;
  l.foot_hind = foot_hind;
  l.pivot = 0.5 * (foot_front + foot_hind);
  const Eigen::Vector3d d = foot_front - foot_hind;
  l.length = d.norm();
  if (!(l.length > 1e-9)) return l;
  l.a = d / l.length;
  const Eigen::Vector3d n = up_world.cross(l.a);
  if (!(n.norm() > 1e-6)) return l;  // vertical line
  l.n = n.normalized();
  l.z = l.a.cross(l.n);
  l.R_v.col(0) = l.a;
  l.R_v.col(1) = l.n;
  l.R_v.col(2) = l.z;
  l.valid = true;
  return l;
}

VirtualVector virtual_coordinates(const SupportLine& line, StancePair pair, const model::ConfigVector& q) {
  VirtualVector y = VirtualVector::Zero();
  const Eigen::Matrix3d R = model::base_quaternion(q).normalized().toRotationMatrix();
  const Eigen::Vector3d r = q.head<3>() - line.pivot;
  const double s = line.a.dot(r);
  const Eigen::Vector3d lv = r - s * line.a;
  const double l = lv.norm();
  const double y_p = std::atan2(-lv.dot(line.n), lv.dot(line.z));
  // R_v^T R = Rx(psi) Ry(pitch) Rz(yaw)
  const Eigen::Matrix3d M = line.R_v.transpose() * R;
  const double pitch = std::asin(std::clamp(M(0, 2), -1.0, 1.0));
  const double psi = std::atan2(-M(1, 2), M(2, 2));
  const double yaw = std::atan2(-M(0, 1), M(0, 0));
  y[kYp] = y_p;
  y[kYh] = wrap_angle(psi - y_p);
  y[kYm + kMs] = s;
  y[kYm + kMl] = l;
  y[kYm + kMpitch] = pitch;
  y[kYm + kMyaw] = yaw;
  const StanceLegs legs = stance_legs(pair);
  for (int k = 0; k < 2; ++k)
    y.segment<3>(kYm + kMswing + 3 * k) = q.segment<3>(model::q_index_of_joint(first_joint_of(legs.swing[k])));
  return y;
}

void trunk_pose_from_virtual(const SupportLine& line, const VirtualVector& y, Eigen::Matrix3d& R, Eigen::Vector3d& o) {
  const double y_p = y[kYp];
  o = line.pivot + y[kYm + kMs] * line.a + y[kYm + kMl] * (std::cos(y_p) * line.z - std::sin(y_p) * line.n);
  R = line.R_v * rot_x(y_p + y[kYh]) * rot_y(y[kYm + kMpitch]) * rot_z(y[kYm + kMyaw]);
}

model::IkStatus configuration_from_virtual(const model::Model& model, const SupportLine& line, StancePair pair,
                                           const VirtualVector& y, const model::JointVector& q_branch,
                                           model::ConfigVector& q_out) {
  Eigen::Matrix3d R;
  Eigen::Vector3d o;
  trunk_pose_from_virtual(line, y, R, o);
  const StanceLegs legs = stance_legs(pair);
  model::JointVector joints = q_branch;
  model::IkStatus status = model::IkStatus::Ok;
  const model::Leg stance[2] = {legs.front, legs.hind};
  const Eigen::Vector3d feet[2] = {line.foot_front, line.foot_hind};
  for (int i = 0; i < 2; ++i) {
    const int j0 = first_joint_of(stance[i]);
    const Eigen::Vector3d p_fi = R.transpose() * (feet[i] - o);  // p_fi(y), eq. (21)
    const model::LegIkResult ik = model::leg_inverse_kinematics(model, stance[i], p_fi, q_branch.segment<3>(j0));
    joints.segment<3>(j0) = ik.q;
    if (!ik.ok() && status == model::IkStatus::Ok) status = ik.status;
  }
  for (int k = 0; k < 2; ++k) joints.segment<3>(first_joint_of(legs.swing[k])) = y.segment<3>(kYm + kMswing + 3 * k);
  o += y[kY0] * line.n;
  q_out = model::make_configuration(o, Eigen::Quaterniond(R), joints);
  return status;
}

}  // namespace hyq::support_line
