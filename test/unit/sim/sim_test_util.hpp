#pragma once
// Shared helpers of the hyq_sim tests: the robot, postures, worlds.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "hyq/sim/robot_description.hpp"
#include "hyq/sim/sim_world.hpp"

namespace simtest {

inline const std::vector<std::string>& joint_names() {
  static const std::vector<std::string> names{"lf_haa_joint", "lf_hfe_joint", "lf_kfe_joint", "rf_haa_joint",
                                              "rf_hfe_joint", "rf_kfe_joint", "lh_haa_joint", "lh_hfe_joint",
                                              "lh_kfe_joint", "rh_haa_joint", "rh_hfe_joint", "rh_kfe_joint"};
  return names;
}
inline const std::vector<std::string>& foot_names() {
  static const std::vector<std::string> names{"lf_foot", "rf_foot", "lh_foot", "rh_foot"};
  return names;
}

inline const hyq::sim::RobotDescription& robot() {
  static const hyq::sim::RobotDescription r =
      hyq::sim::RobotDescription::from_urdf_file(HYQ_URDF, joint_names(), foot_names());
  return r;
}

constexpr double kG = 9.81;

// HyQ's home posture (config/sim.yaml).
inline Eigen::VectorXd home_q() {
  Eigen::VectorXd q(12);
  q << -0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5;
  return q;
}

inline hyq::sim::Posture posture(const Eigen::Vector3d& base, const Eigen::VectorXd& q,
                                 const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  hyq::sim::Posture p;
  p.base_position = base;
  p.base_orientation = orientation;
  p.q = q;
  return p;
}

// Joint angles uniformly inside the limits, `margin` rad away from them.
inline Eigen::VectorXd random_q(std::mt19937& rng, double margin) {
  Eigen::VectorXd q(12);
  for (int i = 0; i < 12; ++i) {
    const auto& j = robot().joints[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(j.lower + margin, j.upper - margin)(rng);
  }
  return q;
}

inline Eigen::Quaterniond random_orientation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// PD to a posture: kp (q_des - q) - kd qd.
inline Eigen::VectorXd pd(const hyq::sim::WorldState& s, const Eigen::VectorXd& q_des, double kp = 400,
                          double kd = 12) {
  return kp * (q_des - s.q) - kd * s.qd;
}

// World feet (sphere centres) from RobotDescription::forward_kinematics.
inline std::vector<Eigen::Vector3d> fk_feet(const hyq::sim::Posture& p) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = p.base_orientation.normalized().toRotationMatrix();
  base.translation() = p.base_position;
  std::vector<Eigen::Isometry3d> poses;
  robot().forward_kinematics(base, p.q, poses);
  std::vector<Eigen::Vector3d> feet;
  for (const auto& f : robot().feet) feet.push_back(poses[static_cast<std::size_t>(f.body)] * f.centre_in_body);
  return feet;
}

}  // namespace simtest
