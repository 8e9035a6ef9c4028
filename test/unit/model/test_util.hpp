#pragma once
// Shared helpers of the hyq_model tests: the model, random states, finite differences.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hyq/model/hyq_model.hpp"

namespace hm = hyq::model;

namespace testutil {

inline const hm::Model& hyq_model() {
  static const hm::Model model = hm::Model::from_urdf_file(HYQ_TEST_URDF);
  return model;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Joint angles uniformly inside the limits (shrunk by `margin` rad).
inline hm::JointVector random_joints(std::mt19937& rng, const hm::Model& m, double margin = 0.0) {
  hm::JointVector j;
  for (int i = 0; i < hm::kNumJoints; ++i)
    j[i] = uniform(rng, m.lower_limits()[i] + margin, m.upper_limits()[i] - margin);
  return j;
}

inline hm::ConfigVector random_config(std::mt19937& rng, const hm::Model& m = hyq_model()) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond quat(n(rng), n(rng), n(rng), n(rng));
  const Eigen::Vector3d p(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, 0, 1));
  return hm::make_configuration(p, quat, random_joints(rng, m));
}

inline hm::TangentVector random_velocity(std::mt19937& rng, double scale = 1.0) {
  hm::TangentVector v;
  for (int i = 0; i < hm::kNv; ++i) v[i] = scale * uniform(rng, -1, 1);
  return v;
}

inline hm::TangentVector unit(int i) {
  hm::TangentVector e = hm::TangentVector::Zero();
  e[i] = 1.0;
  return e;
}

/// Central finite difference of f along the curve q(t) = integrate(q, dir, t) at t = 0.
template <typename F>
Eigen::MatrixXd fd_along(const F& f, const hm::ConfigVector& q, const hm::TangentVector& dir, double h) {
  const Eigen::MatrixXd fp = f(hm::integrate(q, dir, h));
  const Eigen::MatrixXd fm = f(hm::integrate(q, dir, -h));
  return (fp - fm) / (2.0 * h);
}

/// Central-difference Jacobian (rows of f, 18 columns) wrt the tangent directions.
template <typename F>
Eigen::MatrixXd fd_jacobian(const F& f, const hm::ConfigVector& q, double h = 1e-6) {
  Eigen::MatrixXd J;
  for (int i = 0; i < hm::kNv; ++i) {
    const Eigen::MatrixXd c = fd_along(f, q, unit(i), h);
    if (i == 0) J.resize(c.size(), hm::kNv);
    J.col(i) = Eigen::Map<const Eigen::VectorXd>(c.data(), c.size());
  }
  return J;
}

inline double rel_err(const Eigen::MatrixXd& a, const Eigen::MatrixXd& truth) {
  const double n = truth.norm();
  return (a - truth).norm() / (n > 0.0 ? n : 1.0);
}

/// vee of the skew-symmetric part of a 3x3 matrix.
inline Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

/// World CoM and rotation of every body, from forward kinematics.
struct BodyPoses {
  std::vector<Eigen::Vector3d> com;
  std::vector<Eigen::Matrix3d> R;
};
inline BodyPoses body_poses(const hm::Model& m, const hm::ConfigVector& q) {
  hm::Data d(m);
  hm::forward_kinematics(m, d, q);
  BodyPoses bp;
  for (int i = 0; i < m.num_bodies(); ++i) {
    bp.com.push_back(d.oMi[i].act(m.body(i).inertia.com()));
    bp.R.push_back(d.oMi[i].R);
  }
  return bp;
}

/// Per-body world CoM velocity and angular velocity for velocity v, by central
/// finite differences of the body poses along integrate(q, v, t).
inline void fd_body_velocities(const hm::Model& m, const hm::ConfigVector& q, const hm::TangentVector& v,
                               std::vector<Eigen::Vector3d>& cdot, std::vector<Eigen::Vector3d>& omega,
                               double h = 1e-6) {
  const BodyPoses p = body_poses(m, hm::integrate(q, v, h));
  const BodyPoses n = body_poses(m, hm::integrate(q, v, -h));
  const BodyPoses c = body_poses(m, q);
  cdot.clear();
  omega.clear();
  for (int i = 0; i < m.num_bodies(); ++i) {
    cdot.push_back((p.com[i] - n.com[i]) / (2 * h));
    const Eigen::Matrix3d Rdot = (p.R[i] - n.R[i]) / (2 * h);
    omega.push_back(vee(Rdot * c.R[i].transpose()));
  }
}

/// Rotational inertia of body i about its CoM, world axes.
inline Eigen::Matrix3d world_inertia_about_com(const hm::Model& m, int i, const Eigen::Matrix3d& R) {
  return R * m.body(i).inertia.inertia_about_com() * R.transpose();
}

}  // namespace testutil
