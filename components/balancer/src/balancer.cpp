// One balancer cycle (balancer.hpp).
#include "hyq/balancer/balancer.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <cmath>

#include "hyq/model/configuration.hpp"
#include "hyq/model/dynamics.hpp"
#include "hyq/model/kinematics.hpp"

namespace hyq::balancer {

namespace {

constexpr double kPi = 3.14159265358979323846;
inline double wrap_angle(double x) { return (x > kPi || x <= -kPi) ? std::remainder(x, 2.0 * kPi) : x; }

bool input_finite(const BalancerInput& in) {
  if (!in.base_position.allFinite() || !in.base_orientation.coeffs().allFinite() ||
      !in.base_linear_velocity.allFinite() || !in.base_angular_velocity.allFinite() || !in.q.allFinite() ||
      !in.qd.allFinite() || !in.y_m_ref.allFinite() || !in.yd_m_ref.allFinite() || !in.ydd_m_ff.allFinite())
    return false;
  const PreviewWindow& w = in.y_h_reference;
  if (w.count < 1 || w.count > kMaxPreviewSamples || !(w.dt > 0.0) || !std::isfinite(w.dt)) return false;
  for (int k = 0; k < w.count; ++k)
    if (!std::isfinite(w.y_d[static_cast<size_t>(k)])) return false;
  const double qn = in.base_orientation.norm();
  if (!(qn > 0.5 && qn < 2.0)) return false;
  return in.stance == StancePair::RF_LH || in.stance == StancePair::LF_RH;
}

}  // namespace

const char* to_string(Feedforward f) { return f == Feedforward::Paper ? "paper" : "inverse_dynamics"; }

const char* to_string(BalancerVerdict v) {
  switch (v) {
    case BalancerVerdict::Ok:
      return "ok";
    case BalancerVerdict::InvalidInput:
      return "invalid input";
    case BalancerVerdict::FeetTooClose:
      return "stance feet too close (or support line vertical)";
    case BalancerVerdict::TrunkOnLine:
      return "trunk origin on the support line";
    case BalancerVerdict::SingularStanceLeg:
      return "stance leg near a singularity";
    case BalancerVerdict::TcNotPositive:
      return "T_c^2 not positive: posture cannot balance";
    case BalancerVerdict::GvTooSmall:
      return "|G_v| too small: hip cannot move the CoM across the line";
    case BalancerVerdict::SolveFailed:
      return "balance solve singular";
    case BalancerVerdict::IkFailed:
      return "q_vip: stance leg IK failed";
  }
  return "unknown";
}

Balancer::Balancer(const model::Model& model, const BalancerParams& params)
    : model_(model), params_(params), ws_(model), gravity_(model.gravity().norm()) {}

void Balancer::impedance_gains(StancePair pair, BalancerOutput& out) const {
  const model::StanceSet st = stance_set(pair);
  for (model::Leg leg : model::kAllLegs) {
    const bool stance = st[static_cast<size_t>(model::leg_index(leg))];
    const int j0 = model::joint_index(leg, model::LegJoint::HAA);
    out.kp.segment<3>(j0) = stance ? params_.kp_stance : params_.kp_swing;
    out.kd.segment<3>(j0) = stance ? params_.kd_stance : params_.kd_swing;
  }
}

void Balancer::hold(const BalancerInput& in, BalancerVerdict verdict, BalancerOutput& out) {
  out.verdict = verdict;
  out.qd_vip.setZero();
  out.qdd_bal.setZero();
  if (verdict == BalancerVerdict::InvalidInput && !(in.q.allFinite() && in.base_orientation.coeffs().allFinite())) {
    out.q_vip.setZero();
    out.tau_ff.setZero();
    out.kp.setZero();  // nothing sensible to hold
    out.kd.setZero();
    return;
  }
  out.q_vip = in.q;
  const double qn = in.base_orientation.norm();
  const Eigen::Quaterniond quat = qn > 1e-9 ? in.base_orientation : Eigen::Quaterniond::Identity();
  ws_.q =
      model::make_configuration(in.base_position.allFinite() ? in.base_position : Eigen::Vector3d::Zero(), quat, in.q);
  const StancePair pair = (in.stance == StancePair::LF_RH) ? StancePair::LF_RH : StancePair::RF_LH;
  model::compute_gravity_compensation(model_, ws_.data, ws_.q, stance_set(pair), ws_.gravity_compensation);
  out.tau_ff = ws_.gravity_compensation.tau;
  out.tau_paper = out.tau_ff;
  impedance_gains(pair, out);
}

BalancerVerdict Balancer::step(const BalancerInput& in, BalancerOutput& out) {
  out = BalancerOutput{};
  out.stance = in.stance;
  BalancerVerdict verdict = input_finite(in) ? BalancerVerdict::Ok : BalancerVerdict::InvalidInput;
  if (verdict == BalancerVerdict::Ok) verdict = support_and_states(in, out);
  if (verdict == BalancerVerdict::Ok) verdict = dynamics_and_law(in, out);
  if (verdict == BalancerVerdict::Ok) verdict = solve_and_reference(in, out);
  if (verdict != BalancerVerdict::Ok) {
    hold(in, verdict, out);
    return out.verdict;
  }
  feedforward(in, out);
  impedance_gains(in.stance, out);
  out.verdict = BalancerVerdict::Ok;
  return out.verdict;
}

// Steps 1-2: the support line, the virtual states (eqs. 1-5), the kinematic
// mapping G_j (eqs. 6-19) and the virtual velocities.
BalancerVerdict Balancer::support_and_states(const BalancerInput& in, BalancerOutput& out) {
  model::Data& data = ws_.data;
  const Eigen::Quaterniond quat = in.base_orientation.normalized();
  const Eigen::Matrix3d R = quat.toRotationMatrix();
  ws_.q = model::make_configuration(in.base_position, quat, in.q);
  ws_.v_measured.head<3>() = R.transpose() * in.base_linear_velocity;
  ws_.v_measured.segment<3>(3) = in.base_angular_velocity;
  ws_.v_measured.tail<model::kNumJoints>() = in.qd;

  // 1. Support line and virtual states, eqs. (1)-(5).
  model::forward_kinematics(model_, data, ws_.q);
  model::foot_jacobians_from_kinematics(model_, data, false);
  const StanceLegs legs = stance_legs(in.stance);
  const int k1 = ws_.k1 = model::leg_index(legs.front), k2 = ws_.k2 = model::leg_index(legs.hind);
  const Eigen::Vector3d up_world = -model_.gravity() / gravity_;
  const SupportLine& line = ws_.line = make_support_line(data.foot_pos_world[k1], data.foot_pos_world[k2], up_world);
  if (!line.valid || line.length < params_.min_foot_distance) {
    return BalancerVerdict::FeetTooClose;
  }
  const int c1 = model::v_index_of_joint(model::joint_index(legs.front, model::LegJoint::HAA));
  const int c2 = model::v_index_of_joint(model::joint_index(legs.hind, model::LegJoint::HAA));
  const Eigen::Vector3d v_f1 = data.J_foot_base[k1].middleCols<3>(c1) * ws_.v_measured.segment<3>(c1);
  const Eigen::Vector3d v_f2 = data.J_foot_base[k2].middleCols<3>(c2) * ws_.v_measured.segment<3>(c2);
  ws_.states = compute_virtual_states(data.foot_pos_base[k1], data.foot_pos_base[k2], v_f1, v_f2,
                                      R.transpose() * up_world, in.base_angular_velocity);
  const VirtualPendulumState& st = ws_.states;
  if (!st.valid) {
    return BalancerVerdict::TrunkOnLine;
  }
  out.y_p = st.y_p;
  out.y_h = st.y_h;
  out.yd_p = st.yd_p;
  out.yd_h = st.yd_h;

  // 2. Kinematic mapping G_j (eqs. 6-19) and the virtual velocities.
  KinematicMapping& km = ws_.mapping;
  const MappingStatus ms = compute_mapping(data, line, in.stance, params_.min_leg_inverse_condition, km);
  if (ms != MappingStatus::Ok) {
    return ms == MappingStatus::SingularStanceLeg ? BalancerVerdict::SingularStanceLeg
           : ms == MappingStatus::BadLine         ? BalancerVerdict::FeetTooClose
                                                  : BalancerVerdict::TrunkOnLine;
  }
  ws_.y = virtual_coordinates(line, in.stance, ws_.q);
  ws_.y[kYp] = st.y_p;  // eqs. (3)-(4); equal to the chart's
  ws_.y[kYh] = st.y_h;
  if (params_.sigma_base_linear > 0 && params_.sigma_base_angular > 0 && params_.sigma_joint_rate > 0) {
    model::TangentVector w;
    w.head<3>().setConstant(1.0 / (params_.sigma_base_linear * params_.sigma_base_linear));
    w.segment<3>(3).setConstant(1.0 / (params_.sigma_base_angular * params_.sigma_base_angular));
    w.tail<model::kNumJoints>().setConstant(1.0 / (params_.sigma_joint_rate * params_.sigma_joint_rate));
    ws_.yd = weighted_virtual_velocity(km, ws_.v_measured, w);
    out.yd_p = ws_.yd[kYp];
    out.yd_h = ws_.yd[kYh];
  } else {
    ws_.yd = decompose_velocity(km, ws_.v_measured, st.yd_p, st.yd_h);
  }
  out.yd_0 = ws_.yd[kY0];
  ws_.yd[kY0] = 0.0;
  ws_.v.noalias() = km.G * ws_.yd;  // eq. (6), feet fixed
  out.y_m = ws_.y.tail<kNumMotion>();
  out.yd_m = ws_.yd.tail<kNumMotion>();

  return BalancerVerdict::Ok;
}

// Steps 3-5: the model terms, g_j and the virtual dynamics; the external
// moment; gains, preview and the four-term law; the motion controller.
BalancerVerdict Balancer::dynamics_and_law(const BalancerInput& in, BalancerOutput& out) {
  model::Data& data = ws_.data;
  KinematicMapping& km = ws_.mapping;
  const VirtualPendulumState& st = ws_.states;
  // 3. Model terms, g_j, virtual dynamics (docs/balance_controller.md §5).
  model::compute_all_terms(model_, data, ws_.q, ws_.v);
  compute_mapping_bias(data, ws_.yd, km);
  VirtualDynamics& vd = ws_.dynamics;
  compute_virtual_dynamics(data, km, gravity_, vd);
  out.L = vd.L;
  out.L_dot = vd.L_dot;
  out.L_ddot = vd.L_ddot;
  out.com_distance = vd.d;
  out.T_c2 = vd.T_c2;
  out.T_c = vd.T_c;
  out.G_v = vd.G_v;
  out.Y1 = vd.Y1;
  out.Y2 = vd.Y2;
  if (!(vd.T_c2 > params_.min_T_c2)) {
    return BalancerVerdict::TcNotPositive;
  }
  if (!(std::abs(vd.G_v) >= params_.min_abs_G_v)) {
    return BalancerVerdict::GvTooSmall;
  }

  // External moment about the line: L_dot = -m g d + M (momentum balance).
  if (params_.observer_bandwidth > 0.0) {
    if (!(in.dt_s > 0.0)) {
      observer_.reset();
    } else if (in.stance != observer_pair_) {
      if (params_.keep_moment_across_pairs) {
        observer_.restart_keeping_moment();
      } else {
        observer_.reset();
      }
    }
    observer_pair_ = in.stance;
    if (in.other_feet_loaded && in.dt_s > 0.0) {
      observer_.restart_keeping_moment();  // held; L_hat restarts once they are off the ground
    } else {
      observer_.update(vd.L, vd.L_dot, in.dt_s, params_.observer_bandwidth, params_.max_external_moment);
    }
    out.external_moment = observer_.M_hat;
  } else {
    out.external_moment = 0.0;
  }
  const double L_dot = vd.L_dot + out.external_moment;
  out.L_dot = L_dot;

  // 4. Gains (docs/balance_controller.md §2), preview (docs/balance_controller.md §3), four-term law.
  const double p = params_.pole_factor > 0.0 ? params_.pole_factor / vd.T_c : params_.pole;
  out.pole = p;
  out.gains = four_term_gains(p, vd.T_c2, vd.Y1);
  // The hip offset that carries the estimated moment: at constant L a hip
  // move dy_h shifts the CoM by G_v dy_h, and L_dot = 0 at d = M/(m g);
  // -Y2 = 1/(m g G_v) (docs/balance_controller.md §1).
  const double hip_offset =
      std::clamp(-params_.hip_share * out.external_moment * vd.Y2, -params_.max_hip_offset, params_.max_hip_offset);
  out.y_c = preview_filter(in.y_h_reference, vd.T_c) + hip_offset;
  out.L_dddot = balance_law(out.gains, vd.L, L_dot, vd.L_ddot, st.y_h, out.y_c);

  // 5. Motion controller on y_m.
  MotionVector e = in.y_m_ref - out.y_m;
  e[kMpitch] = wrap_angle(e[kMpitch]);
  e[kMyaw] = wrap_angle(e[kMyaw]);
  out.ydd_m = in.ydd_m_ff + params_.motion_kp.cwiseProduct(e) + params_.motion_kd.cwiseProduct(in.yd_m_ref - out.yd_m);

  return BalancerVerdict::Ok;
}

// Steps 6-7: the combined solve (eq. 23), q_ddot, and the reference q_vip, q_dot_vip.
BalancerVerdict Balancer::solve_and_reference(const BalancerInput& in, BalancerOutput& out) {
  KinematicMapping& km = ws_.mapping;
  const VirtualDynamics& vd = ws_.dynamics;
  const SupportLine& line = ws_.line;
  // 6. Combined solve, eq. (23); q_ddot = G_j y_ddot + g_j (eq. 6).
  BalanceSolution& sol = ws_.solution;
  if (!solve_balance(vd.Hv, vd.Cv, out.L_dddot, out.ydd_m, gravity_, sol)) {
    return BalancerVerdict::SolveFailed;
  }
  out.ydd_p = sol.ydd[kYp];
  out.ydd_h = sol.ydd[kYh];
  out.w_h = sol.w[kYh];
  ws_.vdot.noalias() = km.G * sol.ydd;
  ws_.vdot += km.g;
  out.qdd_bal = ws_.vdot.tail<model::kNumJoints>();

  // 7. q_dot_vip (eq. 6 with the desired y_dot_m) and q_vip (eq. 21).
  VirtualVector y_des = ws_.yd;
  y_des.tail<kNumMotion>() = in.yd_m_ref;
  out.qd_vip = (km.G * y_des).tail<model::kNumJoints>();
  y_des = ws_.y;
  y_des[kY0] = 0.0;
  y_des.tail<kNumMotion>() = in.y_m_ref;
  const model::IkStatus ik = configuration_from_virtual(model_, line, in.stance, y_des, in.q, ws_.q_vip);
  if (ik != model::IkStatus::Ok && ik != model::IkStatus::OutOfLimits) {
    return BalancerVerdict::IkFailed;
  }
  // A posture reachable only beyond a joint's limits (a stance HAA at its
  // stop while the hip swings): the joint stays at its limit, the balancer
  // goes on and says so; refusing would drop the robot.
  out.q_vip = ws_.q_vip.tail<model::kNumJoints>().cwiseMax(model_.lower_limits()).cwiseMin(model_.upper_limits());
  out.q_vip_saturated = ik == model::IkStatus::OutOfLimits;

  return BalancerVerdict::Ok;
}

// Step 8: the feedforward torques, either way, with the load transfer and the effort limits.
void Balancer::feedforward(const BalancerInput& in, BalancerOutput& out) {
  model::Data& data = ws_.data;
  const SupportLine& line = ws_.line;
  const int k1 = ws_.k1, k2 = ws_.k2;
  // 8a. Inverse dynamics: H v_dot + C = [0; tau] + J_c^T lambda. The base rows
  // fix lambda up to the squeeze along the line (null vector [a; -a]); the
  // minimum-norm lambda has none.
  const model::TangentVector tau_full = data.M * ws_.vdot + data.nle;
  Eigen::Matrix<double, 6, 6> A;
  A.leftCols<3>() = data.J_foot_world[k1].leftCols<6>().transpose();
  A.rightCols<3>() = data.J_foot_world[k2].leftCols<6>().transpose();
  model::Vector6d nu;
  nu << line.a, -line.a;
  nu /= std::sqrt(2.0);
  const Eigen::Matrix<double, 6, 6> N = A.transpose() * A + nu * nu.transpose();
  const model::Vector6d lambda = N.ldlt().solve(A.transpose() * tau_full.head<6>());
  out.base_wrench_residual = (tau_full.head<6>() - A * lambda).norm();
  out.foot_force[0] = lambda.head<3>();
  out.foot_force[1] = lambda.tail<3>();
  out.tau_inverse_dynamics = tau_full.tail<model::kNumJoints>();
  out.tau_inverse_dynamics.noalias() -=
      data.J_foot_world[k1].rightCols<model::kNumJoints>().transpose() * lambda.head<3>();
  out.tau_inverse_dynamics.noalias() -=
      data.J_foot_world[k2].rightCols<model::kNumJoints>().transpose() * lambda.tail<3>();

  // 8b. The paper's feedforward: K_B q_ddot_bal + gravity compensation (eq. 20).
  model::compute_gravity_compensation(model_, data, ws_.q, stance_set(in.stance), ws_.gravity_compensation);
  const model::StanceSet ss = stance_set(in.stance);
  for (model::Leg leg : model::kAllLegs) {
    const int j0 = model::joint_index(leg, model::LegJoint::HAA);
    const Eigen::Vector3d& kb = ss[static_cast<size_t>(model::leg_index(leg))] ? params_.kb_stance : params_.kb_swing;
    out.tau_paper.segment<3>(j0) = kb.cwiseProduct(out.qdd_bal.segment<3>(j0));
  }
  out.tau_paper += ws_.gravity_compensation.tau;
  out.tau_ff = params_.feedforward == Feedforward::Paper ? out.tau_paper : out.tau_inverse_dynamics;
  // Load transfer at a change of stance pair: from the old pair's last
  // tau_ff to the new one's, consecutive cycles only (dt > 0).
  if (params_.load_transfer_s > 0.0) {
    if (have_last_tau_ && in.stance != last_pair_ && in.dt_s > 0.0) {
      transfer_tau0_ = last_tau_ff_;
      transfer_elapsed_ = 0.0;
    } else if (transfer_elapsed_ >= 0.0) {
      transfer_elapsed_ = in.dt_s > 0.0 ? transfer_elapsed_ + in.dt_s : -1.0;
    }
    if (transfer_elapsed_ >= 0.0 && transfer_elapsed_ < params_.load_transfer_s) {
      const double x = transfer_elapsed_ / params_.load_transfer_s;
      const double a = x * x * (3.0 - 2.0 * x);
      out.tau_ff = (1.0 - a) * transfer_tau0_ + a * out.tau_ff;
    } else {
      transfer_elapsed_ = -1.0;
    }
    last_tau_ff_ = out.tau_ff;
    last_pair_ = in.stance;
    have_last_tau_ = true;
  }
  const model::JointVector& effort = model_.effort_limits();
  out.tau_ff_saturated = (out.tau_ff.array().abs() > effort.array()).any();
  out.tau_ff = out.tau_ff.cwiseMax(-effort).cwiseMin(effort);
}

void ExternalMomentObserver::update(double L, double gravity_moment, double dt, double bandwidth, double max_moment) {
  if (!started || !(dt > 0.0)) {
    L_hat = L;
    if (!(dt > 0.0)) M_hat = 0.0;
    started = true;
    return;
  }
  const double e = L - L_hat;
  L_hat += dt * (gravity_moment + M_hat + 2.0 * bandwidth * e);
  M_hat += dt * bandwidth * bandwidth * e;
  M_hat = std::clamp(M_hat, -max_moment, max_moment);
}

}  // namespace hyq::balancer
