#pragma once
// Synthetic sensor data generated from the model itself: the base follows a
// known smooth trajectory (sinusoidal sway in x, y, z, roll, pitch, yaw plus
// an optional constant forward velocity) while the feet stay at fixed world
// footholds, or swing between footholds on a given schedule. Joint angles come
// from the leg IK of the feet in base coordinates, joint rates from the leg
// Jacobians, gyro = true angular velocity, accel = R^T (a - g), torques such
// that the ground reaction force on each stance foot is (0, 0, F) in world:
// tau_leg = h_leg - J_leg^T R^T f (h = the model's non_linear_effects, qdd ignored,
// as the estimator assumes). Seeded Gaussian noise and constant biases on top.
// The feet are spheres of foot_radius (their centres are the "feet") which,
// with foot_rolling, roll on the ground without slipping: in stance the
// material contact point is at rest, the contact is r below the centre and
// the centre moves with r (omega_shank x e_z), omega_shank the world angular
// velocity of the lower leg, so a stance foot centre drifts while the leg
// turns (the IK targets are these centres). A swing keeps the drift reached.
// Also used by the benchmark (realistic input).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hyq/estimator/estimator.hpp"
#include "hyq/model/hyq_model.hpp"

namespace synth {

namespace hm = hyq::model;
namespace he = hyq::estimator;

/// Sensor noise: stds per sample and constant biases.
struct Noise {
  double gyro_std = 0.0, accel_std = 0.0, q_std = 0.0, qd_std = 0.0, orientation_std = 0.0;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();

  /// The levels of the brief / the simulator's noise model.
  static Noise realistic() {
    Noise n;
    n.gyro_std = 0.005;
    n.accel_std = 0.05;
    n.q_std = 0.001;
    n.qd_std = 0.05;
    n.orientation_std = 0.002;
    n.gyro_bias = Eigen::Vector3d(0.01, -0.01, 0.01);
    n.accel_bias = Eigen::Vector3d(0.05, -0.05, 0.05);
    return n;
  }
};

/// One swing of a foot: lifted at t_lift, put down at t_land, displaced by
/// `displacement` (world), apex `height` above the line between the footholds.
struct FootSwing {
  double t_lift = 0.0, t_land = 0.0;
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
  double height = 0.06;
};

struct Config {
  double dt = 0.001;
  Eigen::Vector3d position_amplitude{0.03, 0.025, 0.015};       // m
  Eigen::Vector3d position_frequency{0.4, 0.3, 0.5};            // Hz
  Eigen::Vector3d rpy_amplitude{0.03, 0.025, 0.04};             // rad
  Eigen::Vector3d rpy_frequency{0.35, 0.45, 0.25};              // Hz
  Eigen::Vector3d rpy_offset = Eigen::Vector3d::Zero();         // rad, constant
  Eigen::Vector3d constant_velocity = Eigen::Vector3d::Zero();  // m/s, world
  /// The base stands still (at rest, no acceleration) until this time [s].
  double start_delay_s = 0.0;
  /// constant_velocity is reached smoothly over this time after the start [s].
  double velocity_ramp_s = 1.0;
  /// Report tau = joint torque + D qd (D = URDF damping), as the simulator
  /// does (it applies the damping on top of the torque it reports).
  bool damping_in_torque = true;
  bool imu_has_orientation = true;
  Noise noise;
  unsigned seed = 1;
  std::array<std::vector<FootSwing>, hm::kNumLegs> swings;
  /// World z force on a foot [N] (default: weight shared by the stance feet, 0 in swing).
  std::function<double(int leg, double t, bool stance, int n_stance)> normal_force;
  double foot_radius = 0.02175;
  /// Stance feet roll (HyQ's spherical feet); false: point feet, the centres
  /// stay at their footholds.
  bool foot_rolling = true;
};

struct Truth {
  double t = 0.0;
  Eigen::Vector3d position, linear_velocity, angular_velocity, com, com_velocity;  // world, world, base, world, world
  Eigen::Quaterniond orientation;
  std::array<Eigen::Vector3d, hm::kNumLegs> feet_world;  ///< sphere centres
  std::array<Eigen::Vector3d, hm::kNumLegs> rolled;      ///< centre displacement by rolling so far, world
  hm::StanceSet stance;
  std::array<double, hm::kNumLegs> normal_force;
};

struct Sample {
  he::EstimatorInput input;
  Truth truth;
};

class SyntheticRobot {
 public:
  SyntheticRobot(const hm::Model& model, Config config)
      : model_(model), cfg_(std::move(config)), data_(model), rng_(cfg_.seed) {
    // Footholds: the home posture with the feet (sphere centres) at z =
    // radius, i.e. the ground at z = 0, base at x = y = 0, yaw 0.
    const hm::JointVector home = hm::home_joint_positions();
    double mean_z = 0.0;
    for (int i = 0; i < hm::kNumLegs; ++i) {
      home_base_[i] = hm::leg_forward_kinematics(model_, static_cast<hm::Leg>(i), home.segment<3>(3 * i));
      mean_z += home_base_[i].z() / hm::kNumLegs;
    }
    p0_ = Eigen::Vector3d(0.0, 0.0, cfg_.foot_radius - mean_z);
    for (int i = 0; i < hm::kNumLegs; ++i) {
      footholds_[i] = p0_ + home_base_[i];
      footholds_[i].z() = cfg_.foot_radius;
    }
    q_prev_ = home;
    for (Eigen::Vector3d& d : rolled_) d.setZero();
  }

  /// Base height at t = 0 (ground at 0).
  double initial_height() const { return p0_.z(); }
  const hm::Model& model() const { return model_; }

  /// Samples k = 0 .. n-1 (call once per robot; the noise sequence and the
  /// rolling continue: sample() must be called for k = 0, 1, 2, ... in turn).
  std::vector<Sample> generate(int n) {
    std::vector<Sample> out;
    out.reserve(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) out.push_back(sample(k));
    return out;
  }

  Sample sample(int k) {
    const double t = k * cfg_.dt;
    const double tm = std::max(0.0, t - cfg_.start_delay_s);  // motion time
    Sample s;
    Truth& tr = s.truth;
    tr.t = t;
    // --- base trajectory: x = x0 + A (1 - cos wt) (+ v t), exact derivatives.
    Eigen::Vector3d p, pd, pdd, rpy, rpyd;
    for (int a = 0; a < 3; ++a) {
      const double w = 2.0 * M_PI * cfg_.position_frequency[a];
      const double A = cfg_.position_amplitude[a];
      const double moving = t > cfg_.start_delay_s ? 1.0 : 0.0;
      // Forward motion: v s(tm / T), s = smoothstep 3 u^2 - 2 u^3 up to T.
      const double T = cfg_.velocity_ramp_s, u = std::min(1.0, tm / T), v = cfg_.constant_velocity[a];
      const double x_ramp = u < 1.0 ? v * T * (u * u * u - 0.5 * u * u * u * u) : v * (0.5 * T + (tm - T));
      const double v_ramp = v * u * u * (3.0 - 2.0 * u);
      const double a_ramp = u < 1.0 ? v * 6.0 * u * (1.0 - u) / T : 0.0;
      p[a] = p0_[a] + A * (1.0 - std::cos(w * tm)) + x_ramp;
      pd[a] = A * w * std::sin(w * tm) + v_ramp;
      pdd[a] = moving * A * w * w * std::cos(w * tm) + a_ramp;
      const double wr = 2.0 * M_PI * cfg_.rpy_frequency[a];
      const double Ar = cfg_.rpy_amplitude[a];
      rpy[a] = cfg_.rpy_offset[a] + Ar * (1.0 - std::cos(wr * tm));
      rpyd[a] = Ar * wr * std::sin(wr * tm);
    }
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d R = Rz * Ry * Rx;
    // R = Rz Ry Rx: omega_body = Rx^T Ry^T (yawd z) + Rx^T (pitchd y) + rolld x.
    const Eigen::Vector3d omega = Rx.transpose() * Ry.transpose() * Eigen::Vector3d(0, 0, rpyd[2]) +
                                  Rx.transpose() * Eigen::Vector3d(0, rpyd[1], 0) + Eigen::Vector3d(rpyd[0], 0, 0);

    // --- feet
    int n_stance = 0;
    std::array<Eigen::Vector3d, hm::kNumLegs> foot_vel;
    for (int i = 0; i < hm::kNumLegs; ++i) {
      foot_at(i, t, tr.feet_world[i], foot_vel[i], tr.stance[i]);
      tr.feet_world[i] += rolled_[i];
      tr.rolled[i] = rolled_[i];
      n_stance += tr.stance[i] ? 1 : 0;
    }
    hm::JointVector q, qd;
    std::array<Eigen::Matrix3d, hm::kNumLegs> J;
    std::array<Eigen::Vector3d, hm::kNumLegs> pb;
    for (int i = 0; i < hm::kNumLegs; ++i) {
      const hm::Leg leg = static_cast<hm::Leg>(i);
      pb[i] = R.transpose() * (tr.feet_world[i] - p);
      const hm::LegIkResult ik = hm::leg_inverse_kinematics(model_, leg, pb[i], q_prev_.segment<3>(3 * i));
      if (!ik.ok()) throw std::runtime_error("synthetic robot: IK failed: " + hm::describe(model_, leg, ik));
      q.segment<3>(3 * i) = ik.q;
      J[i] = hm::leg_jacobian(model_, leg, ik.q).J;
    }
    if (cfg_.foot_rolling && cfg_.foot_radius > 0.0)
      rolling_foot_velocities(q, R, omega, pd, pb, J, tr.stance, foot_vel);
    for (int i = 0; i < hm::kNumLegs; ++i) {
      const Eigen::Vector3d pb_dot = R.transpose() * (foot_vel[i] - pd) - omega.cross(pb[i]);
      qd.segment<3>(3 * i) = J[i].inverse() * pb_dot;
      // Explicit Euler to the next sample (the centre stays at z = r: its
      // rolling velocity is horizontal).
      if (cfg_.foot_rolling && tr.stance[i]) rolled_[i] += cfg_.dt * foot_vel[i];
    }
    q_prev_ = q;

    const hm::ConfigVector qf = hm::make_configuration(p, Eigen::Quaterniond(R), q);
    hm::TangentVector vf;
    vf << R.transpose() * pd, omega, qd;
    const hm::TangentVector h = hm::non_linear_effects(model_, data_, qf, vf);
    hm::JointVector tau;
    const double weight = model_.total_mass() * model_.gravity().norm();
    for (int i = 0; i < hm::kNumLegs; ++i) {
      double fz = tr.stance[i] ? weight / n_stance : 0.0;
      if (cfg_.normal_force) fz = cfg_.normal_force(i, t, tr.stance[i], n_stance);
      tr.normal_force[i] = fz;
      const Eigen::Vector3d f_world(0.0, 0.0, fz);
      tau.segment<3>(3 * i) = h.segment<3>(6 + 3 * i) - J[i].transpose() * (R.transpose() * f_world);
      if (cfg_.damping_in_torque)
        tau.segment<3>(3 * i) += model_.damping().segment<3>(3 * i).cwiseProduct(qd.segment<3>(3 * i));
    }
    hm::compute_center_of_mass(model_, data_, qf, vf);

    tr.position = p;
    tr.orientation = Eigen::Quaterniond(R);
    tr.linear_velocity = pd;
    tr.angular_velocity = omega;
    tr.com = data_.com;
    tr.com_velocity = data_.com_vel;

    // --- sensors
    const Noise& nz = cfg_.noise;
    he::EstimatorInput& in = s.input;
    in.stamp_ns = static_cast<int64_t>(k) * static_cast<int64_t>(std::llround(cfg_.dt * 1e9)) + stamp_offset_ns_;
    for (int j = 0; j < hm::kNumJoints; ++j) {
      in.q[j] = q[j] + gauss(nz.q_std);
      in.qd[j] = qd[j] + gauss(nz.qd_std);
    }
    in.tau = tau;
    in.gyro = omega + nz.gyro_bias + gauss3(nz.gyro_std);
    in.accel = R.transpose() * (pdd - model_.gravity()) + nz.accel_bias + gauss3(nz.accel_std);
    in.imu_has_orientation = cfg_.imu_has_orientation;
    const Eigen::Vector3d e = gauss3(nz.orientation_std);
    in.imu_orientation = cfg_.imu_has_orientation ? tr.orientation * he::quaternion_from_rotation_vector(e)
                                                  : Eigen::Quaterniond::Identity();
    return s;
  }

  /// Added to every stamp (e.g. to start a second run later in robot time).
  void set_stamp_offset(int64_t ns) { stamp_offset_ns_ = ns; }

 private:
  void foot_at(int i, double t, Eigen::Vector3d& pos, Eigen::Vector3d& vel, bool& stance) const {
    Eigen::Vector3d foothold = footholds_[i];
    for (const FootSwing& sw : cfg_.swings[i]) {
      if (t < sw.t_lift) break;
      if (t < sw.t_land) {
        // s = (1 - cos pi tau) / 2 along the displacement, h sin^2(pi tau) up:
        // zero velocity at lift-off and touch-down.
        const double T = sw.t_land - sw.t_lift, tau = (t - sw.t_lift) / T;
        const double sg = 0.5 * (1.0 - std::cos(M_PI * tau)), sgd = 0.5 * M_PI / T * std::sin(M_PI * tau);
        pos = foothold + sg * sw.displacement + Eigen::Vector3d(0, 0, sw.height * std::pow(std::sin(M_PI * tau), 2));
        vel = sgd * sw.displacement + Eigen::Vector3d(0, 0, sw.height * M_PI / T * std::sin(2.0 * M_PI * tau));
        stance = false;
        return;
      }
      foothold += sw.displacement;
    }
    pos = foothold;
    vel.setZero();
    stance = true;
  }

  /// Stance feet: the centre velocity of a sphere rolling without slipping,
  /// c_dot = r (omega_shank x e_z), omega_shank = R (omega + A qd_leg) (A: the
  /// leg's angular Jacobian, base frame) with qd_leg = J^-1 (R^T (c_dot - pd)
  /// - omega x p^B): linear in c_dot, solved exactly.
  void rolling_foot_velocities(const hm::JointVector& q, const Eigen::Matrix3d& R, const Eigen::Vector3d& omega,
                               const Eigen::Vector3d& pd, const std::array<Eigen::Vector3d, hm::kNumLegs>& pb,
                               const std::array<Eigen::Matrix3d, hm::kNumLegs>& J, const hm::StanceSet& stance,
                               std::array<Eigen::Vector3d, hm::kNumLegs>& foot_vel) {
    // Joint axes in the base frame: FK with the base at the identity.
    hm::forward_kinematics(model_, data_,
                           hm::make_configuration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), q));
    Eigen::Matrix3d ez_cross;
    ez_cross << 0, -1, 0, 1, 0, 0, 0, 0, 0;  // [e_z]x
    for (int i = 0; i < hm::kNumLegs; ++i) {
      if (!stance[i]) continue;
      const hm::Leg leg = static_cast<hm::Leg>(i);
      Eigen::Matrix3d A;
      const hm::Model::LegGeometry& g = model_.leg(leg);
      const int bodies[3] = {g.haa_body, g.hfe_body, g.kfe_body};
      for (int j = 0; j < 3; ++j) {
        const hm::Model::Body& b = model_.body(bodies[j]);
        if (b.joint != 3 * i + j) throw std::logic_error("synthetic robot: unexpected leg joint order");
        A.col(j) = data_.oMi[static_cast<size_t>(bodies[j])].R * b.axis;
      }
      // c_dot = -r [e_z]x (c + M c_dot),  M = R A J^-1 R^T,
      // c = R omega - R A J^-1 (R^T pd + omega x p^B).
      const Eigen::Matrix3d AJi = A * J[i].inverse();
      const Eigen::Matrix3d M = R * AJi * R.transpose();
      const Eigen::Vector3d c = R * omega - R * AJi * (R.transpose() * pd + omega.cross(pb[i]));
      const double r = cfg_.foot_radius;
      foot_vel[i] = (Eigen::Matrix3d::Identity() + r * ez_cross * M).lu().solve(-r * (ez_cross * c));
    }
  }

  double gauss(double std) { return std > 0.0 ? std * normal_(rng_) : 0.0; }
  Eigen::Vector3d gauss3(double std) {
    // Fixed order of the draws (x, y, z).
    const double x = gauss(std), y = gauss(std), z = gauss(std);
    return Eigen::Vector3d(x, y, z);
  }

  const hm::Model& model_;
  Config cfg_;
  hm::Data data_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<Eigen::Vector3d, hm::kNumLegs> home_base_, footholds_;
  std::array<Eigen::Vector3d, hm::kNumLegs> rolled_;  // rolling displacement of each centre, world
  Eigen::Vector3d p0_;
  hm::JointVector q_prev_;
  int64_t stamp_offset_ns_ = 0;
};

/// Angle of the rotation between two orientations [rad].
inline double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return he::rotation_vector(a.conjugate() * b).norm();
}

}  // namespace synth
