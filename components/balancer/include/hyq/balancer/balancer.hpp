#pragma once
// The balancer: one control cycle (paper §III-V) from the estimated state to
// the impedance reference (q_vip, q_dot_vip, tau_ff, Kp, Kd; eqs. 20-21).
//
// Per step:
//  1. FK; stance feet -> support line; virtual states y_p, y_h, y_p_dot, y_h_dot (eqs. 1-5)
//  2. G_j (eqs. 6-19); y_m from the chart, y_0_dot and y_m_dot by least squares
//     of the measured v; v = G_j y_dot (feet-fixed projection of the measurement)
//  3. model terms at (q, v); g_j; virtual dynamics Hv, Cv, J_d, L, L_dot, L_ddot,
//     T_c, G_v, Y1, Y2 (docs/balance_controller.md §1, §5); refuse if |G_v| or T_c^2 too small
//  4. gains (docs/balance_controller.md §2), preview y_c (§3), L_dddot from the four-term law
//  5. y_ddot_m = y_ddot_m,ff + Kp_m (y_m,ref - y_m) + Kd_m (y_dot_m,ref - y_dot_m)
//  6. eq. 23 -> y_ddot_p, y_ddot_h, w_h, w_m; q_ddot = G_j y_ddot + g_j (q_ddot_bal)
//  7. q_dot_vip = joints of G_j [0, y_dot_p, y_dot_h, y_dot_m,ref]; q_vip = q(y)
//     with the current y_p, y_h and y_m,ref (eq. 21, leg IK)
//  8. tau_ff: inverse dynamics (H v_dot + C with the foot forces that carry it,
//     no squeeze along the line; realises w, gravity included) or the paper's
//     K_B q_ddot_bal + gravity compensation (eq. 20)
// No allocation after construction (the workspace is preallocated).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

#include "hyq/balancer/balance_solve.hpp"
#include "hyq/balancer/gains.hpp"
#include "hyq/balancer/kinematic_mapping.hpp"
#include "hyq/balancer/preview_filter.hpp"
#include "hyq/balancer/types.hpp"
#include "hyq/balancer/virtual_dynamics.hpp"
#include "hyq/balancer/virtual_states.hpp"
#include "hyq/model/data.hpp"
#include "hyq/model/gravity_compensation.hpp"
#include "hyq/model/model.hpp"

namespace hyq::balancer {

enum class Feedforward : int {
  InverseDynamics = 0,  ///< joint torques realising the virtual forces w (gravity included)
  Paper = 1,            ///< K_B q_ddot_bal + gravity compensation (eq. 20)
};
const char* to_string(Feedforward f);

struct BalancerParams {
  /// Closed-loop pole p [1/s] (all four at -p): p = pole_factor / T_c when
  /// pole_factor > 0, else p = pole.
  double pole = 7.5;
  double pole_factor = 2.0;
  double min_abs_G_v = 1e-3;                ///< [m/rad] refuse below
  double min_T_c2 = 1e-4;                   ///< [s^2] refuse below (T_c^2 <= 0: cannot balance)
  double min_foot_distance = 0.1;           ///< [m] stance feet apart
  double min_leg_inverse_condition = 0.02;  ///< stance leg Jacobians
  Feedforward feedforward = Feedforward::InverseDynamics;
  /// Impedance gains per joint (haa, hfe, kfe), stance and swing legs.
  Eigen::Vector3d kp_stance{400.0, 400.0, 400.0}, kd_stance{12.0, 12.0, 12.0};
  Eigen::Vector3d kp_swing{400.0, 400.0, 400.0}, kd_swing{8.0, 8.0, 4.0};
  /// K_B of eq. 20 (diagonal) [N m s^2 / rad], for Feedforward::Paper.
  Eigen::Vector3d kb_stance{1.0, 1.0, 0.5}, kb_swing{0.2, 0.2, 0.1};
  /// Motion controller PD on y_m (types.hpp order) [1/s^2], [1/s]; zero = y_ddot_m,ff only.
  MotionVector motion_kp = MotionVector::Constant(100.0);
  MotionVector motion_kd = MotionVector::Constant(20.0);
  /// Velocity estimate: 0 = eqs. (2), (5) for y_p_dot, y_h_dot and least
  /// squares for the rest; > 0 = weighted least squares of the whole measured
  /// v (weighted_virtual_velocity) with these standard deviations of the base
  /// linear velocity [m/s], base angular velocity [rad/s] and joint rates
  /// [rad/s] (noisy encoder rates then count less than the estimator's twist).
  double sigma_base_linear = 0.005, sigma_base_angular = 0.005, sigma_joint_rate = 0.05;
  /// External moment about the support line (a push, a cable): a momentum
  /// observer estimates it from L and the gravity moment, L_dot = -m g d + M,
  /// and the law uses L_dot with M included, so a constant push is carried
  /// by leaning the whole robot (y_p) instead of bending the hip (y_h).
  /// Observer poles both at -observer_bandwidth [1/s]; 0 = off (M = 0).
  double observer_bandwidth = 2.0;
  double max_external_moment = 50.0;  ///< [N m] the estimate is clamped to +-this
  /// Share of M_hat the hip carries: the hip command becomes
  /// y_c + hip_share M_hat / (m g G_v), the hip offset that at constant L
  /// puts the CoM where L_dot = 0 (d = M/(m g), docs/balance_controller.md §1). 0 = the whole
  /// robot leans (y_p) and a push's end swings the hip the other way as far
  /// as its start did; 1 = the hip holds the offset and only returns.
  double hip_share = 0.0;
  double max_hip_offset = 0.1;  ///< [rad] bound of that offset (a model error read as a moment)
  /// Keep M_hat at a change of stance pair (the lines are nearly parallel, so
  /// a push's moment about the new line is nearly the same); false = restart at 0.
  bool keep_moment_across_pairs = false;
  /// Load transfer at a change of stance pair (a walk's lift-off): tau_ff
  /// blends from the last one of the old pair to the new pair's over this
  /// long (smoothstep), so the legs that were carrying the robot are not
  /// unloaded in one cycle; 0 = off (the paper: an abrupt switch).
  double load_transfer_s = 0.15;
};

/// Momentum observer of the external moment M about the support line:
///   L_hat_dot = -m g d + M_hat + k1 (L - L_hat),   M_hat_dot = k2 (L - L_hat),
/// k1 = 2 w, k2 = w^2 (both poles at -w). Integrated once per balancer step.
struct ExternalMomentObserver {
  double L_hat = 0.0, M_hat = 0.0;
  bool started = false;
  void reset() { L_hat = M_hat = 0.0, started = false; }
  /// A new line, or other feet loaded: L_hat restarts from the next L, M_hat is kept.
  void restart_keeping_moment() { started = false; }
  void update(double L, double gravity_moment, double dt, double bandwidth, double max_moment);
};

struct BalancerInput {
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();               ///< world
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();  ///< base -> world
  Eigen::Vector3d base_linear_velocity = Eigen::Vector3d::Zero();        ///< WORLD coordinates
  Eigen::Vector3d base_angular_velocity = Eigen::Vector3d::Zero();       ///< BASE coordinates
  model::JointVector q = model::JointVector::Zero(), qd = model::JointVector::Zero();
  StancePair stance = StancePair::RF_LH;
  PreviewWindow y_h_reference;  ///< y_d samples from now (docs/balance_controller.md §3)
  /// Time since the previous step [s]; <= 0 (or a new stance pair) restarts
  /// the external-moment observer.
  double dt_s = 0.0;
  /// A foot other than the stance pair's is on the ground (the estimator's
  /// contacts: the start's and end's FullStance, a touch-down, the alignment
  /// on four feet). The ground then carries a moment about the line that is
  /// no push, so the external-moment observer holds its estimate instead of
  /// reading that support as one (a walk's final FullStance read ~4 N m).
  bool other_feet_loaded = false;
  /// Motion coordinates (types.hpp): reference, its rate, feedforward acceleration.
  MotionVector y_m_ref = MotionVector::Zero(), yd_m_ref = MotionVector::Zero(), ydd_m_ff = MotionVector::Zero();
};

enum class BalancerVerdict : int {
  Ok = 0,
  InvalidInput,  ///< NaN/Inf, bad quaternion, bad preview window
  FeetTooClose,  ///< or support line vertical
  TrunkOnLine,
  SingularStanceLeg,
  TcNotPositive,  ///< T_c^2 <= min_T_c2: the posture topples the wrong way / cannot balance
  GvTooSmall,     ///< |G_v| < min_abs_G_v: the hip cannot move the CoM across the line
  SolveFailed,
  IkFailed,  ///< q_vip unreachable (beyond the joint limits only: clamped, see q_vip_saturated)
};
const char* to_string(BalancerVerdict v);

struct BalancerOutput {
  BalancerVerdict verdict = BalancerVerdict::InvalidInput;
  // Impedance reference (eq. 20). On refusal: hold the measured posture with
  // zero velocity and gravity compensation over the stance feet.
  model::JointVector q_vip = model::JointVector::Zero(), qd_vip = model::JointVector::Zero();
  model::JointVector tau_ff = model::JointVector::Zero(), kp = model::JointVector::Zero(),
                     kd = model::JointVector::Zero();
  /// tau_ff was clamped to the URDF's effort limits (a reference beyond them
  /// is out of range for the joint impedance, which would reject all of it)
  bool tau_ff_saturated = false;
  /// q_vip was reachable only beyond a joint limit and is clamped to it
  bool q_vip_saturated = false;
  model::JointVector qdd_bal = model::JointVector::Zero();               ///< joint part of G_j y_ddot + g_j
  model::JointVector tau_inverse_dynamics = model::JointVector::Zero();  ///< feedforward (a) and (b), both
  model::JointVector tau_paper = model::JointVector::Zero();
  std::array<Eigen::Vector3d, 2> foot_force{
      Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero()};       ///< front, hind ground reaction (world) of the inverse dynamics
  double base_wrench_residual = 0.0;  ///< |unbalanced base wrench| of that split (0 = consistent)
  // Published state (hyq/balancer/state).
  StancePair stance = StancePair::RF_LH;
  double y_p = 0.0, y_h = 0.0, yd_p = 0.0, yd_h = 0.0;
  double ydd_p = 0.0, ydd_h = 0.0;
  double L = 0.0, L_dot = 0.0, L_ddot = 0.0, L_dddot = 0.0;
  double T_c = 0.0, T_c2 = 0.0, G_v = 0.0, Y1 = 0.0, Y2 = 0.0;
  double y_c = 0.0;
  double com_distance = 0.0;  ///< d = n . (CoM - pivot), the CoM distance to the support line (signed)
  double pole = 0.0;
  FourTermGains gains;
  MotionVector y_m = MotionVector::Zero(), yd_m = MotionVector::Zero(), ydd_m = MotionVector::Zero();
  double external_moment = 0.0;  ///< M_hat: estimated external moment about the line [N m]
  double yd_0 = 0.0;  ///< least-squares velocity across the line (should be ~0: feet slipping / inconsistent state)
  double w_h = 0.0;
};

/// Preallocated per-cycle workspace (exposed for tests and diagnostics).
struct BalancerWorkspace {
  explicit BalancerWorkspace(const model::Model& model) : data(model) {}
  model::Data data;
  model::ConfigVector q;
  model::TangentVector v_measured, v;  ///< v = G_j y_dot
  VirtualPendulumState states;
  KinematicMapping mapping;
  VirtualVector y, yd;
  VirtualDynamics dynamics;
  BalanceSolution solution;
  model::TangentVector vdot;
  model::GravityCompensation gravity_compensation;
  model::ConfigVector q_vip;
  SupportLine line;    ///< of the stance feet
  int k1 = 0, k2 = 0;  ///< the stance feet's leg indices (front, hind)
};

class Balancer {
 public:
  /// Keeps a reference to `model` (must outlive the Balancer). Allocates the workspace.
  Balancer(const model::Model& model, const BalancerParams& params);
  /// One cycle; fills `out` (see BalancerOutput for refusal). No allocation.
  BalancerVerdict step(const BalancerInput& in, BalancerOutput& out);

  const BalancerParams& params() const { return params_; }
  void set_params(const BalancerParams& p) { params_ = p; }
  const BalancerWorkspace& workspace() const { return ws_; }
  const model::Model& model() const { return model_; }

 private:
  void hold(const BalancerInput& in, BalancerVerdict verdict, BalancerOutput& out);
  BalancerVerdict support_and_states(const BalancerInput& in, BalancerOutput& out);
  BalancerVerdict dynamics_and_law(const BalancerInput& in, BalancerOutput& out);
  BalancerVerdict solve_and_reference(const BalancerInput& in, BalancerOutput& out);
  void feedforward(const BalancerInput& in, BalancerOutput& out);
  void impedance_gains(StancePair pair, BalancerOutput& out) const;
  const model::Model& model_;
  BalancerParams params_;
  BalancerWorkspace ws_;
  ExternalMomentObserver observer_;
  StancePair observer_pair_ = StancePair::RF_LH;
  // load transfer (BalancerParams::load_transfer_s)
  bool have_last_tau_ = false;
  StancePair last_pair_ = StancePair::RF_LH;
  model::JointVector last_tau_ff_ = model::JointVector::Zero(), transfer_tau0_ = model::JointVector::Zero();
  double transfer_elapsed_ = -1.0;  ///< < 0: no transfer under way
  double gravity_;
};

}  // namespace hyq::balancer
