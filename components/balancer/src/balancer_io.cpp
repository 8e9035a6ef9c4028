#include "balancer_io.hpp"

#include <cmath>

#include "hyq/runtime/eigen_msg.hpp"

namespace hyq::balancer::io {

namespace {
using hyq::runtime::Config;
using hyq::runtime::to_vec3;
namespace hb = hyq::balancer;

Eigen::Vector3d vec3(const Config& cfg, const std::string& key, const Eigen::Vector3d& fallback) {
  const auto v = cfg.get_vector(key, 3, {fallback[0], fallback[1], fallback[2]});
  return {v[0], v[1], v[2]};
}

}  // namespace

hb::BalancerParams read_params(const Config& cfg) {
  hb::BalancerParams p;
  p.pole = cfg.get<double>("pole", p.pole);
  p.pole_factor = cfg.get<double>("pole_factor", p.pole_factor);
  if (!(p.pole > 0) && !(p.pole_factor > 0)) cfg.fail("pole", "pole or pole_factor must be positive");
  p.min_abs_G_v = cfg.get<double>("refuse.min_abs_G_v", p.min_abs_G_v);
  p.min_T_c2 = cfg.get<double>("refuse.min_T_c2", p.min_T_c2);
  p.min_foot_distance = cfg.get<double>("refuse.min_foot_distance", p.min_foot_distance);
  p.min_leg_inverse_condition = cfg.get<double>("refuse.min_leg_inverse_condition", p.min_leg_inverse_condition);
  const std::string ff = cfg.get<std::string>("feedforward", "inverse_dynamics");
  if (ff == "inverse_dynamics")
    p.feedforward = hb::Feedforward::InverseDynamics;
  else if (ff == "paper")
    p.feedforward = hb::Feedforward::Paper;
  else
    cfg.fail("feedforward", "must be inverse_dynamics or paper");
  p.kp_stance = vec3(cfg, "gains.kp_stance", p.kp_stance);
  p.kd_stance = vec3(cfg, "gains.kd_stance", p.kd_stance);
  p.kp_swing = vec3(cfg, "gains.kp_swing", p.kp_swing);
  p.kd_swing = vec3(cfg, "gains.kd_swing", p.kd_swing);
  p.kb_stance = vec3(cfg, "gains.kb_stance", p.kb_stance);
  p.kb_swing = vec3(cfg, "gains.kb_swing", p.kb_swing);
  const auto mkp = cfg.get_vector("motion.kp", 10, std::vector<double>(p.motion_kp.data(), p.motion_kp.data() + 10));
  const auto mkd = cfg.get_vector("motion.kd", 10, std::vector<double>(p.motion_kd.data(), p.motion_kd.data() + 10));
  p.sigma_base_linear = cfg.get<double>("velocity_estimate.sigma_base_linear", p.sigma_base_linear);
  p.sigma_base_angular = cfg.get<double>("velocity_estimate.sigma_base_angular", p.sigma_base_angular);
  p.sigma_joint_rate = cfg.get<double>("velocity_estimate.sigma_joint_rate", p.sigma_joint_rate);
  p.observer_bandwidth = cfg.get<double>("external_moment.observer_bandwidth", p.observer_bandwidth);
  p.max_external_moment = cfg.get<double>("external_moment.max_n_m", p.max_external_moment);
  p.hip_share = cfg.get<double>("external_moment.hip_share", p.hip_share);
  if (!(p.hip_share >= 0.0 && p.hip_share <= 1.0)) cfg.fail("external_moment.hip_share", "must be within [0, 1]");
  p.max_hip_offset = cfg.get<double>("external_moment.max_hip_offset_rad", p.max_hip_offset);
  if (!(p.max_hip_offset >= 0.0)) cfg.fail("external_moment.max_hip_offset_rad", "must not be negative");
  p.keep_moment_across_pairs = cfg.get<bool>("external_moment.keep_across_pairs", p.keep_moment_across_pairs);
  p.load_transfer_s = cfg.get<double>("load_transfer_s", p.load_transfer_s);
  if (!(p.load_transfer_s >= 0.0)) cfg.fail("load_transfer_s", "must not be negative");
  p.motion_kp = Eigen::Map<const hb::MotionVector>(mkp.data());
  p.motion_kd = Eigen::Map<const hb::MotionVector>(mkd.data());
  return p;
}

bool to_command(const hyq::msg::MotionCommand& m, Command& c) {
  c.stamp_ns = m.header().stamp_ns();
  c.session_id = m.header().session_id();
  c.mode = m.mode();
  c.stance_pair = m.stance_pair();
  if (c.stance_pair > hyq::msg::STANCE_RF_LH) return false;
  const int n = m.y_h_preview_len();
  if (c.stance_pair != hyq::msg::STANCE_NONE &&
      (n < 1 || n > hb::kMaxPreviewSamples || !(m.y_h_preview_dt() > 0) || !std::isfinite(m.y_h_preview_dt())))
    return false;
  c.preview.count = std::max(1, n);
  c.preview.dt = m.y_h_preview_dt() > 0 ? m.y_h_preview_dt() : 0.004;
  for (int i = 0; i < c.preview.count; ++i) {
    c.preview.y_d[i] = m.y_h_preview()[i];
    if (!std::isfinite(c.preview.y_d[i])) return false;
  }
  for (int i = 0; i < hb::kNumMotion; ++i) {
    c.y_m_ref[i] = m.y_m_ref()[i];
    c.yd_m_ref[i] = m.yd_m_ref()[i];
    c.ydd_m_ff[i] = m.ydd_m_ff()[i];
  }
  return c.y_m_ref.allFinite() && c.yd_m_ref.allFinite() && c.ydd_m_ff.allFinite();
}

hb::CycleBaseState to_base_state(const hyq::msg::BaseState& bs, bool usable) {
  hb::CycleBaseState b;
  b.usable = usable;
  b.position = to_vec3(bs.position());
  b.orientation = hyq::runtime::to_quaternion(bs.orientation());
  b.linear_velocity = to_vec3(bs.linear_velocity());
  b.angular_velocity = to_vec3(bs.angular_velocity());
  for (std::size_t f = 0; f < 4; ++f) b.contact[f] = bs.contact()[f];
  return b;
}

hb::CycleCommand to_cycle_command(const Command& c) {
  hb::CycleCommand out;
  out.present = true;
  if (c.stance_pair == hyq::msg::STANCE_LF_RH)
    out.pair = hb::StancePair::LF_RH;
  else if (c.stance_pair == hyq::msg::STANCE_RF_LH)
    out.pair = hb::StancePair::RF_LH;
  const bool lifting = c.mode == hyq::msg::MOTION_LIFT_OFF_14 || c.mode == hyq::msg::MOTION_LIFT_OFF_23;
  const bool landing = c.mode == hyq::msg::MOTION_TOUCH_DOWN_14 || c.mode == hyq::msg::MOTION_TOUCH_DOWN_23;
  out.phase = lifting ? hb::MotionPhase::lift_off : landing ? hb::MotionPhase::touch_down : hb::MotionPhase::other;
  out.preview = c.preview;
  out.y_m_ref = c.y_m_ref;
  out.yd_m_ref = c.yd_m_ref;
  out.ydd_m_ff = c.ydd_m_ff;
  return out;
}

std::uint8_t to_msg_mode(hb::CycleMode m) {
  switch (m) {
    case hb::CycleMode::idle:
      return hyq::msg::BALANCER_IDLE;
    case hb::CycleMode::full_stance:
      return hyq::msg::BALANCER_FULL_STANCE;
    case hb::CycleMode::balance:
      return hyq::msg::BALANCER_BALANCE;
    case hb::CycleMode::lift_off:
      return hyq::msg::BALANCER_LIFT_OFF;
    case hb::CycleMode::touch_down:
      return hyq::msg::BALANCER_TOUCH_DOWN;
    case hb::CycleMode::refused:
      return hyq::msg::BALANCER_REFUSED;
  }
  return hyq::msg::BALANCER_IDLE;
}

void fill_state(const hb::CycleOutput& c, hyq::msg::BalancerState& state) {
  state.mode(to_msg_mode(c.mode));
  state.stance_pair(!c.balancing                       ? hyq::msg::STANCE_NONE
                    : *c.pair == hb::StancePair::LF_RH ? hyq::msg::STANCE_LF_RH
                                                       : hyq::msg::STANCE_RF_LH);
  const hb::BalancerOutput* out = c.balancer;
  const auto v = [&](double x) { return c.valid ? x : 0.0; };
  state.y_p(v(out ? out->y_p : 0.0));
  state.y_h(v(out ? out->y_h : 0.0));
  state.yd_p(v(out ? out->yd_p : 0.0));
  state.yd_h(v(out ? out->yd_h : 0.0));
  state.L(v(out ? out->L : 0.0));
  state.Ld(v(out ? out->L_dot : 0.0));
  state.Ldd(v(out ? out->L_ddot : 0.0));
  state.T_c(v(out ? out->T_c : 0.0));
  state.G_v(c.balancing ? out->G_v : 0.0);
  state.Y1(v(out ? out->Y1 : 0.0));
  state.Y2(v(out ? out->Y2 : 0.0));
  state.y_c(v(out ? out->y_c : 0.0));
  state.com_line_distance(v(out ? out->com_distance : 0.0));
  state.external_moment(v(out ? out->external_moment : 0.0));
}

void fill_reference(const hb::CycleOutput& c, hyq::msg::ImpedanceReference& ref) {
  using hyq::runtime::put;
  ref.mode(hyq::msg::IMPEDANCE_TRACK);
  put(ref.q_des(), c.q_des);
  put(ref.qd_des(), c.qd_des);
  put(ref.tau_ff(), c.tau_ff);
  put(ref.kp(), c.kp);
  put(ref.kd(), c.kd);
  for (std::size_t f = 0; f < 4; ++f) ref.stance()[f] = c.stance[f];
}

}  // namespace hyq::balancer::io
