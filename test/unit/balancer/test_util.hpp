#pragma once
// Shared helpers of the hyq_balancer tests: the model, stance configurations
// built from the chart, tangent-space finite differences, constrained forward
// dynamics of the full model with the two stance feet held.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "hyq/balancer/hyq_balancer.hpp"
#include "hyq/model/hyq_model.hpp"

namespace hm = hyq::model;
namespace hb = hyq::balancer;

namespace btest {

inline const hm::Model& hyq_model() {
  static const hm::Model model = hm::Model::from_urdf_file(HYQ_TEST_URDF);
  return model;
}

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline hb::StanceLegs legs_of(hb::StancePair p) { return hb::stance_legs(p); }

/// Home joints with the swing legs retracted (knees bent further, feet lifted).
inline hm::JointVector retracted_joints(hb::StancePair pair) {
  hm::JointVector j = hm::home_joint_positions();
  for (hm::Leg leg : hb::stance_legs(pair).swing) {
    const int k = hm::joint_index(leg, hm::LegJoint::KFE);
    const bool front = leg == hm::Leg::LF || leg == hm::Leg::RF;
    j[k] = front ? -2.1 : 2.1;
  }
  return j;
}

/// Home posture on flat ground (stance feet at z = 0), swing legs retracted.
inline hm::ConfigVector home_stance(hb::StancePair pair) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  const hm::JointVector j = retracted_joints(pair);
  hm::ConfigVector q = hm::make_configuration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), j);
  hm::forward_kinematics(m, d, q);
  q[2] = -d.foot_pos_world[hm::leg_index(hb::stance_legs(pair).front)].z();
  return q;
}

/// Support line of the stance feet of q.
inline hb::SupportLine line_of(const hm::ConfigVector& q, hb::StancePair pair) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::forward_kinematics(m, d, q);
  const hb::StanceLegs l = hb::stance_legs(pair);
  return hb::make_support_line(d.foot_pos_world[hm::leg_index(l.front)], d.foot_pos_world[hm::leg_index(l.hind)]);
}

/// A stance configuration with the feet of home_stance and chosen virtual
/// coordinates (y_p, y_h) plus offsets of the motion coordinates.
inline hm::ConfigVector stance_configuration(hb::StancePair pair, double y_p, double y_h,
                                             const hb::MotionVector& dy_m = hb::MotionVector::Zero()) {
  const hm::Model& m = hyq_model();
  const hm::ConfigVector q0 = home_stance(pair);
  const hb::SupportLine line = line_of(q0, pair);
  hb::VirtualVector y = hb::virtual_coordinates(line, pair, q0);
  y[hb::kYp] = y_p;
  y[hb::kYh] = y_h;
  y.tail<hb::kNumMotion>() += dy_m;
  hm::ConfigVector q;
  const hm::IkStatus st = hb::configuration_from_virtual(m, line, pair, y, q0.tail<hm::kNumJoints>(), q);
  EXPECT_EQ(st, hm::IkStatus::Ok);
  return q;
}

/// CoM distance across the support line, d = n . (CoM - pivot).
inline double com_distance(const hm::ConfigVector& q, hb::StancePair pair) {
  const hm::Model& m = hyq_model();
  hm::Data d(m);
  hm::compute_center_of_mass(m, d, q);
  const hb::SupportLine line = line_of(q, pair);
  return line.n.dot(d.com - line.pivot);
}

/// The y_p (lean) that puts the CoM over the support line, d = 0, for the
/// given hip angle and motion offsets (Newton on d(y_p), d d / d y_p = -h_com).
inline double balanced_lean(hb::StancePair pair, double y_h, const hb::MotionVector& dy_m = hb::MotionVector::Zero()) {
  double y_p = 0.0;
  for (int it = 0; it < 20; ++it) {
    const hm::ConfigVector q = stance_configuration(pair, y_p, y_h, dy_m);
    const hm::Model& m = hyq_model();
    hm::Data d(m);
    hm::compute_center_of_mass(m, d, q);
    const hb::SupportLine line = line_of(q, pair);
    const double dist = line.n.dot(d.com - line.pivot);
    const double h = line.z.dot(d.com - line.pivot);
    y_p += dist / h;
    if (std::abs(dist) < 1e-13) break;
  }
  return y_p;
}

/// A random "interesting" stance configuration: lean, hip, pitch, yaw, shift, swing legs.
inline hm::ConfigVector random_stance(std::mt19937& rng, hb::StancePair pair) {
  hb::MotionVector dy = hb::MotionVector::Zero();
  dy[hb::kMs] = uniform(rng, -0.05, 0.05);
  dy[hb::kMl] = uniform(rng, -0.05, 0.03);
  dy[hb::kMpitch] = uniform(rng, -0.1, 0.1);
  dy[hb::kMyaw] = uniform(rng, -0.1, 0.1);
  for (int k = 0; k < 6; ++k) dy[hb::kMswing + k] = uniform(rng, -0.1, 0.1);
  return stance_configuration(pair, uniform(rng, -0.1, 0.1), uniform(rng, -0.15, 0.15), dy);
}

inline hb::VirtualVector random_virtual(std::mt19937& rng, double scale = 1.0) {
  hb::VirtualVector y;
  for (int i = 0; i < hb::kNumVirtual; ++i) y[i] = scale * uniform(rng, -1, 1);
  return y;
}

/// A tangent chart at q0: phi(q) = [R0^T (p - p0); log(R0^T R); joints - joints0].
inline hm::TangentVector chart_at(const hm::ConfigVector& q0, const hm::ConfigVector& q) {
  const Eigen::Matrix3d R0 = hm::base_quaternion(q0).normalized().toRotationMatrix();
  const Eigen::Matrix3d R = hm::base_quaternion(q).normalized().toRotationMatrix();
  const Eigen::AngleAxisd aa(R0.transpose() * R);
  hm::TangentVector x;
  x.head<3>() = R0.transpose() * (q.head<3>() - q0.head<3>());
  x.segment<3>(3) = aa.angle() * aa.axis();
  x.tail<hm::kNumJoints>() = q.tail<hm::kNumJoints>() - q0.tail<hm::kNumJoints>();
  return x;
}

/// v = d/dt q(t) at t = 0 (generalized velocity, base twist in base coordinates), central differences.
template <typename F>
hm::TangentVector fd_velocity(const F& q_of_t, double h) {
  const hm::ConfigVector q0 = q_of_t(0.0);
  return (chart_at(q0, q_of_t(h)) - chart_at(q0, q_of_t(-h))) / (2.0 * h);
}

inline double rel_err(const Eigen::MatrixXd& a, const Eigen::MatrixXd& truth) {
  const double n = truth.norm();
  return (a - truth).norm() / (n > 1e-12 ? n : 1.0);
}

/// The two stance feet's stacked world Jacobian (6 x 18) and J_dot v (6), from data.
inline void stance_jacobian(const hm::Data& d, hb::StancePair pair, Eigen::MatrixXd& Jc, Eigen::VectorXd& Jcdv) {
  const hb::StanceLegs l = hb::stance_legs(pair);
  const int k[2] = {hm::leg_index(l.front), hm::leg_index(l.hind)};
  Jc.resize(6, hm::kNv);
  Jcdv.resize(6);
  for (int i = 0; i < 2; ++i) {
    Jc.middleRows(3 * i, 3) = d.J_foot_world[k[i]];
    Jcdv.segment(3 * i, 3) = d.foot_Jdot_v_world[k[i]];
  }
}

/// Forward dynamics with the stance feet held (point contacts, bilateral):
///   H vdot + C = [0; tau] + Jc^T lambda,  Jc vdot + Jcdot v = -kp (p - p0) - kd Jc v.
/// Returns vdot; lambda (front, hind, world) in *lambda if given.
inline hm::TangentVector constrained_forward_dynamics(const hm::Model& m, hm::Data& d, hb::StancePair pair,
                                                      const hm::ConfigVector& q, const hm::TangentVector& v,
                                                      const hm::JointVector& tau,
                                                      const Eigen::Vector3d* feet0 = nullptr, double kp = 0.0,
                                                      double kd = 0.0, Eigen::Matrix<double, 6, 1>* lambda = nullptr) {
  hm::compute_all_terms(m, d, q, v);
  Eigen::MatrixXd Jc;
  Eigen::VectorXd Jcdv;
  stance_jacobian(d, pair, Jc, Jcdv);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(hm::kNv + 6, hm::kNv + 6);
  K.topLeftCorner(hm::kNv, hm::kNv) = d.M;
  K.topRightCorner(hm::kNv, 6) = -Jc.transpose();
  K.bottomLeftCorner(6, hm::kNv) = Jc;
  Eigen::VectorXd rhs(hm::kNv + 6);
  hm::TangentVector f = -d.nle;
  f.tail<hm::kNumJoints>() += tau;
  rhs.head(hm::kNv) = f;
  rhs.tail(6) = -Jcdv;
  if (feet0 != nullptr) {
    const hb::StanceLegs l = hb::stance_legs(pair);
    const int k[2] = {hm::leg_index(l.front), hm::leg_index(l.hind)};
    for (int i = 0; i < 2; ++i)
      rhs.segment(hm::kNv + 3 * i, 3) -= kp * (d.foot_pos_world[k[i]] - feet0[i]) + kd * d.foot_vel_world[k[i]];
  }
  const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
  if (lambda != nullptr) *lambda = x.tail(6);
  return x.head(hm::kNv);
}

/// BalancerInput from a model state (q, v).
inline hb::BalancerInput input_from(const hm::ConfigVector& q, const hm::TangentVector& v, hb::StancePair pair) {
  hb::BalancerInput in;
  in.base_position = q.head<3>();
  in.base_orientation = hm::base_quaternion(q).normalized();
  in.base_linear_velocity = in.base_orientation.toRotationMatrix() * v.head<3>();
  in.base_angular_velocity = v.segment<3>(3);
  in.q = q.tail<hm::kNumJoints>();
  in.qd = v.tail<hm::kNumJoints>();
  in.stance = pair;
  in.y_h_reference.count = 1;
  in.y_h_reference.y_d[0] = 0.0;
  return in;
}

}  // namespace btest
