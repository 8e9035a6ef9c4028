#include "hyq/model/configuration.hpp"

#include <algorithm>
#include <cmath>

#include "hyq/model/spatial.hpp"

namespace hyq::model {

ConfigVector neutral_configuration() {
  ConfigVector q = ConfigVector::Zero();
  q[3] = 1.0;
  return q;
}

JointVector home_joint_positions() {
  JointVector j;
  //    haa   hfe    kfe
  j << -0.2, 0.75, -1.5,  // lf
      -0.2, 0.75, -1.5,   // rf
      -0.2, -0.75, 1.5,   // lh
      -0.2, -0.75, 1.5;   // rh
  return j;
}

ConfigVector make_configuration(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                                const JointVector& joints) {
  ConfigVector q;
  const Eigen::Quaterniond o = orientation.normalized();
  q.head<3>() = position;
  q[3] = o.w();
  q[4] = o.x();
  q[5] = o.y();
  q[6] = o.z();
  q.tail<kNumJoints>() = joints;
  return q;
}

Eigen::Matrix3d rpy_to_rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rotation_to_rpy(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

ConfigVector configuration_from_rpy(const RpyConfigVector& x) {
  const Eigen::Quaterniond o(rpy_to_rotation(x.segment<3>(3)));
  return make_configuration(x.head<3>(), o, x.tail<kNumJoints>());
}

RpyConfigVector configuration_to_rpy(const ConfigVector& q) {
  RpyConfigVector x;
  x.head<3>() = q.head<3>();
  x.segment<3>(3) = rotation_to_rpy(base_quaternion(q).normalized().toRotationMatrix());
  x.tail<kNumJoints>() = q.tail<kNumJoints>();
  return x;
}

void normalize_configuration(ConfigVector& q) { q.segment<4>(3).normalize(); }

void integrate(const ConfigVector& q, const TangentVector& v, double dt, ConfigVector& q_out) {
  // SE(3) exponential of the body twist xi = (v_lin, omega) dt:
  //   R' = R exp([phi]x),  p' = p + R V(phi) v_lin dt,
  //   V = I + (1 - cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2,  t = |phi|.
  const Eigen::Vector3d phi = v.segment<3>(3) * dt;
  const Eigen::Vector3d u = v.head<3>() * dt;
  const double t2 = phi.squaredNorm();
  const double t = std::sqrt(t2);
  double a, b, c;  // a = (1-cos)/t^2, b = (t-sin)/t^3, c = sin(t/2)/t
  if (t < 1e-4) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
    c = 0.5 - t2 / 48.0;
  } else {
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
    c = std::sin(0.5 * t) / t;
  }
  const Eigen::Vector3d pc = phi.cross(u);
  const Eigen::Vector3d dp = u + a * pc + b * phi.cross(pc);
  const Eigen::Quaterniond quat = base_quaternion(q).normalized();
  const Eigen::Quaterniond dq(std::cos(0.5 * t), c * phi.x(), c * phi.y(), c * phi.z());
  const Eigen::Vector3d p_new = q.head<3>() + quat * dp;
  const Eigen::Quaterniond quat_new = (quat * dq).normalized();
  q_out.tail<kNumJoints>() = q.tail<kNumJoints>() + v.tail<kNumJoints>() * dt;
  q_out.head<3>() = p_new;
  q_out[3] = quat_new.w();
  q_out[4] = quat_new.x();
  q_out[5] = quat_new.y();
  q_out[6] = quat_new.z();
}

ConfigVector configuration_derivative(const ConfigVector& q, const TangentVector& v) {
  ConfigVector qd;
  const Eigen::Quaterniond quat = base_quaternion(q);
  qd.head<3>() = quat.normalized() * Eigen::Vector3d(v.head<3>());
  const Eigen::Vector3d w = v.segment<3>(3);
  // 1/2 quat (x) (0, w)
  qd[3] = 0.5 * (-quat.x() * w.x() - quat.y() * w.y() - quat.z() * w.z());
  qd[4] = 0.5 * (quat.w() * w.x() + quat.y() * w.z() - quat.z() * w.y());
  qd[5] = 0.5 * (quat.w() * w.y() + quat.z() * w.x() - quat.x() * w.z());
  qd[6] = 0.5 * (quat.w() * w.z() + quat.x() * w.y() - quat.y() * w.x());
  qd.tail<kNumJoints>() = v.tail<kNumJoints>();
  return qd;
}

}  // namespace hyq::model
