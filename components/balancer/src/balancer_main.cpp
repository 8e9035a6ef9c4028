// hyq_balancer: the balance controller process (paper §III-IV). Steps every
// `period_s` of robot time on the joint-state stamps (250 Hz), with the
// estimator's base state of the same stamp and the motion command due then
// (hyq/runtime/input_schedule.hpp); publishes the impedance reference and the
// balancer state stamped like the joint state. Without a motion command, or
// when it says full stance, it holds the posture it had on entering full
// stance over four feet with gravity compensation; on a stance pair it
// balances (hyq/balancer/balancer.hpp). A posture that cannot balance is
// refused (mode REFUSED: the measured posture is held), never divided by.
#include <hyq/msgs/BalancerStatePubSubTypes.h>
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/ImpedanceReferencePubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "hyq/balancer/balancer.hpp"
#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/step_loop.hpp"

namespace {

using hyq::runtime::Config;
using hyq::runtime::Process;
using hyq::runtime::ProcessState;
namespace topic = hyq::runtime::topic;
namespace hb = hyq::balancer;
namespace hm = hyq::model;
using Vec12 = hm::JointVector;

template <class A>
Vec12 from_array(const A& a) {
  return Eigen::Map<const Vec12>(a.data());
}
Eigen::Vector3d vec3(const Config& cfg, const std::string& key, const Eigen::Vector3d& fallback) {
  const auto v = cfg.get_vector(key, 3, {fallback[0], fallback[1], fallback[2]});
  return {v[0], v[1], v[2]};
}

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
  if (ff == "inverse_dynamics") p.feedforward = hb::Feedforward::InverseDynamics;
  else if (ff == "paper") p.feedforward = hb::Feedforward::Paper;
  else cfg.fail("feedforward", "must be inverse_dynamics or paper");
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

// The motion command as the schedule keeps it.
struct Command {
  std::uint64_t stamp_ns = 0;
  std::uint64_t session_id = 0;
  std::uint8_t mode = hyq::msg::MOTION_FULL_STANCE;
  std::uint8_t stance_pair = hyq::msg::STANCE_NONE;
  hb::PreviewWindow preview;
  hb::MotionVector y_m_ref = hb::MotionVector::Zero(), yd_m_ref = hb::MotionVector::Zero(),
                   ydd_m_ff = hb::MotionVector::Zero();
};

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

int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hm::Model> model = hyq::runtime::load_robot_model(cfg);
  hm::Data data(*model);
  hb::Balancer balancer(*model, read_params(cfg));
  const auto& bp = balancer.params();

  const auto ns = [](double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); };
  const std::uint64_t period_ns = ns(cfg.get<double>("period_s", 0.004));
  if (period_ns == 0) cfg.fail("period_s", "must be positive");
  const std::uint64_t max_base_state_age_ns = ns(cfg.get<double>("max_base_state_age_s", 0.005));
  const double lockstep_wait_s = cfg.get<double>("lockstep_wait_s", 0.2);
  // Encoder rates are differentiated positions: noisy. Every joint state
  // (1 kHz) goes through two first-order low-passes (critically damped, no
  // overshoot) before the balancer uses it; 0 = off.
  const double qd_filter_hz = cfg.get<double>("joint_velocity_filter_hz", 20.0);
  if (qd_filter_hz < 0) cfg.fail("joint_velocity_filter_hz", "must not be negative");
  Vec12 qd_f1 = Vec12::Zero(), qd_f2 = Vec12::Zero();
  std::uint64_t last_js_stamp = 0;
  bool qd_filter_started = false;
  const std::uint64_t command_delay_ns = ns(cfg.get<double>("motion_command.delay_s", 0.001));
  const std::uint64_t command_period_ns = ns(cfg.get<double>("motion_command.period_s", 0.004));
  Vec12 kp_full, kd_full;
  for (int leg = 0; leg < 4; ++leg) {
    kp_full.segment<3>(3 * leg) = bp.kp_stance;
    kd_full.segment<3>(3 * leg) = bp.kd_stance;
  }

  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  auto ref_writer = p.make_writer<hyq::msg::ImpedanceReferencePubSubType>(topic::impedance_reference);
  auto state_writer = p.make_writer<hyq::msg::BalancerStatePubSubType>(topic::balancer_state);

  auto& st = p.status();
  const auto c_refused = st.add_counter("refused_steps");
  const auto c_saturated = st.add_counter("tau_ff_saturated_steps");
  const auto c_q_saturated = st.add_counter("q_vip_saturated_steps");
  const auto c_bad_js = st.add_counter("rejected_joint_state");
  const auto c_bad_mc = st.add_counter("rejected_motion_command");
  const auto c_no_bs = st.add_counter("missing_base_state");
  const auto c_unconverged = st.add_counter("estimator_not_converged");
  const auto c_repeated = st.add_counter("repeated_references");
  st.set_state(ProcessState::waiting, "waiting for joint states");

  // Each step: the base state of its stamp and the motion command due then.
  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader{
      p.reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state)};
  hyq::runtime::StepLoop loop(p, lockstep_wait_s, period_ns);
  hyq::runtime::StampedInput<hyq::msg::BaseStatePubSubType> base_state("base state", p, topic::base_state, {});
  hyq::runtime::ScheduledInput<hyq::msg::MotionCommandPubSubType, Command> commands(
      "motion command", p, topic::motion_command, command_delay_ns, command_period_ns, to_command, c_bad_mc);
  loop.add(base_state);
  loop.add(commands);

  hyq::msg::JointState js;
  hyq::msg::ImpedanceReference ref;
  hyq::msg::BalancerState state;
  Command cmd, due;
  bool have_cmd = false;
  hb::BalancerInput in;
  hb::BalancerOutput out;
  hm::GravityCompensation gc;
  std::uint8_t mode = hyq::msg::BALANCER_IDLE;
  Vec12 q_hold = Vec12::Zero();
  std::optional<std::uint64_t> last_balance_stamp;
  bool published_balance = false;
  std::string last_detail;

  auto set_mode = [&](std::uint8_t m, const std::string& detail, std::uint64_t stamp) {
    if (m == mode && detail == last_detail) return;
    mode = m;
    last_detail = detail;
    st.set_state(m == hyq::msg::BALANCER_REFUSED ? ProcessState::degraded : ProcessState::running, detail);
    log.info("t = {:.3f} s: {}", stamp * 1e-9, detail);
  };

  js_reader.on_data([&] {
    while (js_reader.take(js)) {
      const std::uint64_t stamp = js.header().stamp_ns();
      const Vec12 q = from_array(js.q()), qd = from_array(js.qd());
      if (!q.allFinite() || !qd.allFinite()) {
        st.increment(c_bad_js);
        continue;
      }
      // the rate filter runs on every joint state
      if (qd_filter_hz <= 0 || !qd_filter_started || js.header().session_id() != loop.session() || stamp <= last_js_stamp ||
          stamp - last_js_stamp > 50'000'000) {
        qd_f1 = qd_f2 = qd;
        qd_filter_started = true;
      } else {
        const double dt = static_cast<double>(stamp - last_js_stamp) * 1e-9;
        const double alpha = 1.0 - std::exp(-2.0 * M_PI * qd_filter_hz * dt);
        qd_f1 += alpha * (qd - qd_f1);
        qd_f2 += alpha * (qd_f1 - qd_f2);
      }
      last_js_stamp = stamp;
      if (loop.on_session(js.header().session_id(), stamp, js.lockstep())) {
        // a new backend: its own timeline; hold what it measures
        have_cmd = false;
        mode = hyq::msg::BALANCER_IDLE;
        published_balance = false;
      }
      if (!loop.step_due(stamp)) continue;
      const std::uint64_t t0 = hyq::runtime::wall_ns();

      loop.gather(stamp, js.lockstep());
      const bool have_bs = base_state.has();
      const hyq::msg::BaseState& bs = base_state.latest();
      while (commands.pop_due(stamp, due)) {
        cmd = due;
        have_cmd = true;
      }
      const bool bs_ok = have_bs && bs.header().stamp_ns() + max_base_state_age_ns >= stamp && bs.converged();
      if (!have_bs || bs.header().stamp_ns() + max_base_state_age_ns < stamp) st.increment(c_no_bs);
      else if (!bs.converged()) st.increment(c_unconverged);

      const Eigen::Quaterniond orientation =
          bs_ok ? Eigen::Quaterniond(bs.orientation()[0], bs.orientation()[1], bs.orientation()[2], bs.orientation()[3])
                : Eigen::Quaterniond::Identity();
      const bool balance_commanded = have_cmd && cmd.stance_pair != hyq::msg::STANCE_NONE;
      if (balance_commanded && !bs_ok && published_balance) {
        // balancing, but no fresh base state (a stalled estimator): the last
        // reference again, re-stamped, rather than a posture of another mode
        ref.header().stamp_ns(stamp);
        ref_writer.write(ref);
        state.header().stamp_ns(stamp);
        state_writer.write(state);
        st.increment(c_repeated);
        continue;
      }
      const bool balance = bs_ok && balance_commanded;
      hm::StanceSet stance{true, true, true, true};
      Vec12 q_des, qd_des = Vec12::Zero(), tau_ff, kp = kp_full, kd = kd_full;
      if (balance) {
        in.base_position = Eigen::Vector3d(bs.position()[0], bs.position()[1], bs.position()[2]);
        in.base_orientation = orientation;
        in.base_linear_velocity =
            Eigen::Vector3d(bs.linear_velocity()[0], bs.linear_velocity()[1], bs.linear_velocity()[2]);
        in.base_angular_velocity =
            Eigen::Vector3d(bs.angular_velocity()[0], bs.angular_velocity()[1], bs.angular_velocity()[2]);
        in.q = q;
        in.qd = qd_filter_hz > 0 ? qd_f2 : qd;
        in.stance = cmd.stance_pair == hyq::msg::STANCE_LF_RH ? hb::StancePair::LF_RH : hb::StancePair::RF_LH;
        {
          const hm::StanceSet on_line = hb::stanceSet(in.stance);
          in.other_feet_loaded = false;
          for (int f = 0; f < 4; ++f) in.other_feet_loaded |= bs.contact()[f] && !on_line[static_cast<size_t>(f)];
        }
        in.y_h_reference = cmd.preview;
        in.y_m_ref = cmd.y_m_ref;
        in.yd_m_ref = cmd.yd_m_ref;
        in.ydd_m_ff = cmd.ydd_m_ff;
        in.dt_s = last_balance_stamp && stamp > *last_balance_stamp && stamp - *last_balance_stamp <= 3 * period_ns
                      ? static_cast<double>(stamp - *last_balance_stamp) * 1e-9
                      : 0.0;
        last_balance_stamp = stamp;
        const auto verdict = balancer.step(in, out);
        if (out.tau_ff_saturated) st.increment(c_saturated);
        if (out.q_vip_saturated) st.increment(c_q_saturated);
        q_des = out.q_vip;
        qd_des = out.qd_vip;
        tau_ff = out.tau_ff;
        kp = out.kp;
        kd = out.kd;
        stance = hb::stanceSet(in.stance);
        if (verdict == hb::BalancerVerdict::Ok) {
          const bool lifting = cmd.mode == hyq::msg::MOTION_LIFT_OFF_14 || cmd.mode == hyq::msg::MOTION_LIFT_OFF_23;
          const bool landing = cmd.mode == hyq::msg::MOTION_TOUCH_DOWN_14 || cmd.mode == hyq::msg::MOTION_TOUCH_DOWN_23;
          set_mode(lifting ? hyq::msg::BALANCER_LIFT_OFF : landing ? hyq::msg::BALANCER_TOUCH_DOWN : hyq::msg::BALANCER_BALANCE,
                   std::string(lifting ? "lifting off, " : landing ? "touching down, " : "") + "balancing on " +
                       hb::toString(in.stance),
                   stamp);
        } else {
          st.increment(c_refused);
          set_mode(hyq::msg::BALANCER_REFUSED, std::string("refused: ") + hb::toString(verdict), stamp);
        }
      } else {
        // full stance: hold the posture of the entry into it, weight on four feet
        if (mode != hyq::msg::BALANCER_FULL_STANCE) q_hold = q;
        q_des = q_hold;
        hm::computeGravityCompensation(*model, data, hm::makeConfiguration(Eigen::Vector3d::Zero(), orientation, q_des),
                                       stance, gc);
        tau_ff = gc.tau;
        set_mode(hyq::msg::BALANCER_FULL_STANCE,
                 bs_ok ? "full stance" : "full stance (no converged base state yet)", stamp);
      }

      ref.header().stamp_ns(stamp);
      ref.header().session_id(loop.session());
      ref.mode(hyq::msg::IMPEDANCE_TRACK);
      for (int i = 0; i < 12; ++i) {
        ref.q_des()[i] = q_des[i];
        ref.qd_des()[i] = qd_des[i];
        ref.tau_ff()[i] = tau_ff[i];
        ref.kp()[i] = kp[i];
        ref.kd()[i] = kd[i];
      }
      for (int f = 0; f < 4; ++f) ref.stance()[f] = stance[f];
      ref_writer.write(ref);

      state.header().stamp_ns(stamp);
      state.header().session_id(loop.session());
      state.mode(mode);
      state.stance_pair(balance ? cmd.stance_pair : hyq::msg::STANCE_NONE);
      const bool valid = balance && mode != hyq::msg::BALANCER_REFUSED;
      state.y_p(valid ? out.y_p : 0.0);
      state.y_h(valid ? out.y_h : 0.0);
      state.yd_p(valid ? out.yd_p : 0.0);
      state.yd_h(valid ? out.yd_h : 0.0);
      state.L(valid ? out.L : 0.0);
      state.Ld(valid ? out.L_dot : 0.0);
      state.Ldd(valid ? out.L_ddot : 0.0);
      state.T_c(valid ? out.T_c : 0.0);
      state.G_v(balance ? out.G_v : 0.0);
      state.Y1(valid ? out.Y1 : 0.0);
      state.Y2(valid ? out.Y2 : 0.0);
      state.y_c(valid ? out.y_c : 0.0);
      state.com_line_distance(valid ? out.com_distance : 0.0);
      state.external_moment(valid ? out.external_moment : 0.0);
      state_writer.write(state);
      published_balance = balance;
      loop.stepped(stamp, t0);
    }
  });
  p.wait_for_stop();
  js_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_balancer", argc, argv, {}, run); }
