#pragma once
// Small spatial-algebra module (Featherstone, "Rigid Body Dynamics Algorithms"
// (RBDA), ch. 2), written with 3x3 rotations + translations instead of 6x6
// matrices. Vectors are ordered [linear; angular] (as in Pinocchio;
// Featherstone's book orders them [angular; linear]).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hyq/model/types.hpp"

namespace hyq::model {

/// [v]x, the cross-product matrix.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

struct Force;

/// Spatial motion vector (twist / spatial acceleration): linear part at the
/// frame origin and angular part, both in the frame's coordinates.
struct Motion {
  Eigen::Vector3d lin;
  Eigen::Vector3d ang;

  static Motion Zero() { return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}; }
  Motion operator+(const Motion& o) const { return {lin + o.lin, ang + o.ang}; }
  Motion operator-(const Motion& o) const { return {lin - o.lin, ang - o.ang}; }
  Motion operator*(double s) const { return {lin * s, ang * s}; }
  Motion& operator+=(const Motion& o) {
    lin += o.lin;
    ang += o.ang;
    return *this;
  }
  /// Motion cross product  this x m   (RBDA eq. 2.31).
  Motion cross(const Motion& m) const { return {ang.cross(m.lin) + lin.cross(m.ang), ang.cross(m.ang)}; }
  /// Force cross product  this x* f  (RBDA eq. 2.32).
  inline Force cross_force(const Force& f) const;
  double dot(const Force& f) const;
  Vector6d vector() const {
    Vector6d r;
    r << lin, ang;
    return r;
  }
};

/// Spatial force vector (wrench): force and moment about the frame origin.
struct Force {
  Eigen::Vector3d lin;  ///< force
  Eigen::Vector3d ang;  ///< moment about the frame origin

  static Force Zero() { return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}; }
  Force operator+(const Force& o) const { return {lin + o.lin, ang + o.ang}; }
  Force operator-(const Force& o) const { return {lin - o.lin, ang - o.ang}; }
  Force& operator+=(const Force& o) {
    lin += o.lin;
    ang += o.ang;
    return *this;
  }
  Vector6d vector() const {
    Vector6d r;
    r << lin, ang;
    return r;
  }
};

inline Force Motion::cross_force(const Force& f) const {
  return {ang.cross(f.lin), ang.cross(f.ang) + lin.cross(f.lin)};
}
inline double Motion::dot(const Force& f) const { return lin.dot(f.lin) + ang.dot(f.ang); }

/// Rigid transform = pose of a frame B in a frame A: R = rotation of B in A
/// (x_A = R x_B + p), p = origin of B in A coordinates. Acting on spatial
/// vectors: act() maps B coordinates to A coordinates, act_inv() the reverse.
struct SE3 {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;

  static SE3 Identity() { return {Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()}; }
  SE3 operator*(const SE3& o) const { return {R * o.R, p + R * o.p}; }
  SE3 inverse() const { return {R.transpose(), -(R.transpose() * p)}; }

  Eigen::Vector3d act(const Eigen::Vector3d& x) const { return R * x + p; }
  Eigen::Vector3d act_inv(const Eigen::Vector3d& x) const { return R.transpose() * (x - p); }

  Motion act(const Motion& m) const {
    const Eigen::Vector3d w = R * m.ang;
    return {R * m.lin + p.cross(w), w};
  }
  Motion act_inv(const Motion& m) const { return {R.transpose() * (m.lin - p.cross(m.ang)), R.transpose() * m.ang}; }
  Force act(const Force& f) const {
    const Eigen::Vector3d fl = R * f.lin;
    return {fl, R * f.ang + p.cross(fl)};
  }
  Force act_inv(const Force& f) const { return {R.transpose() * f.lin, R.transpose() * (f.ang - p.cross(f.lin))}; }
};

/// Spatial rigid-body inertia (RBDA eq. 2.63), stored as mass m, first mass
/// moment h = m c (c = centre of mass) and rotational inertia Ibar about the
/// frame origin (not about the CoM), all in the frame's coordinates.
struct Inertia {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Ibar = Eigen::Matrix3d::Zero();

  static Inertia Zero() { return {}; }
  /// From mass, CoM and rotational inertia about the CoM.
  static Inertia FromMassComInertia(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& I_com) {
    Inertia I;
    I.m = mass;
    I.h = mass * com;
    I.Ibar = I_com + mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
    return I;
  }
  Eigen::Vector3d com() const { return m > 0.0 ? Eigen::Vector3d(h / m) : Eigen::Vector3d::Zero(); }
  /// Rotational inertia about the CoM.
  Eigen::Matrix3d inertia_about_com() const {
    if (m <= 0.0) return Ibar;
    const Eigen::Vector3d c = h / m;
    return Ibar - m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }

  Force operator*(const Motion& v) const { return {m * v.lin - h.cross(v.ang), Ibar * v.ang + h.cross(v.lin)}; }
  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    Ibar += o.Ibar;
    return *this;
  }
  Inertia operator+(const Inertia& o) const {
    Inertia r = *this;
    r += o;
    return r;
  }

  /// This inertia (given in frame B) expressed in frame A, where X = pose of B in A.
  Inertia transformed_by(const SE3& X) const {
    Inertia r;
    r.m = m;
    const Eigen::Vector3d hr = X.R * h;
    r.h = hr + m * X.p;
    r.Ibar.noalias() = X.R * Ibar * X.R.transpose();
    r.Ibar -= X.p * hr.transpose() + hr * X.p.transpose();
    r.Ibar += (2.0 * hr.dot(X.p) + m * X.p.squaredNorm()) * Eigen::Matrix3d::Identity();
    r.Ibar -= m * X.p * X.p.transpose();
    return r;
  }
  /// 6x6 matrix acting on [lin; ang] motion vectors.
  Matrix6d matrix() const {
    Matrix6d M;
    M.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
    M.topRightCorner<3, 3>() = -skew(h);
    M.bottomLeftCorner<3, 3>() = skew(h);
    M.bottomRightCorner<3, 3>() = Ibar;
    return M;
  }
};

}  // namespace hyq::model
