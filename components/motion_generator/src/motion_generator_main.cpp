// hyq_motion_generator: plays the motion's phases (config `phases`, see
// hyq/motion_generator/motion_generator.hpp) or walks along a line (config
// `walk`, hyq/motion_generator/line_walk.hpp), and answers each balancer state
// with a motion command stamped like it; the posture comes from the
// estimator's base state and the joint state of that stamp.
#include <hyq/msgs/BalancerStatePubSubTypes.h>
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <mutex>
#include <optional>

#include "hyq/model/hyq_model.hpp"
#include "hyq/motion_generator/line_walk.hpp"
#include "hyq/motion_generator/motion_generator.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/step_loop.hpp"

namespace {

using hyq::runtime::Config;
using hyq::runtime::Process;
using hyq::runtime::ProcessState;
namespace topic = hyq::runtime::topic;
namespace mg = hyq::motion_generator;
namespace hb = hyq::balancer;
namespace hm = hyq::model;

std::vector<mg::Phase> read_phases(const Config& cfg) {
  std::vector<mg::Phase> out;
  const YAML::Node list = cfg.node("phases");
  if (!list || !list.IsSequence() || list.size() == 0) cfg.fail("phases", "must be a non-empty list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Config c = cfg.child("phases[" + std::to_string(i) + "]");
    mg::Phase ph;
    const std::string kind = c.get<std::string>("kind");
    if (kind == "full_stance") ph.kind = mg::PhaseKind::FullStance;
    else if (kind == "lift_off") ph.kind = mg::PhaseKind::LiftOff;
    else if (kind == "balance") ph.kind = mg::PhaseKind::Balance;
    else if (kind == "touch_down") ph.kind = mg::PhaseKind::TouchDown;
    else c.fail("kind", "must be full_stance, lift_off, balance or touch_down");
    const std::string pair = c.get<std::string>("pair", "RF_LH");
    if (pair == "RF_LH") ph.pair = hb::StancePair::RF_LH;
    else if (pair == "LF_RH") ph.pair = hb::StancePair::LF_RH;
    else c.fail("pair", "must be RF_LH or LF_RH");
    ph.duration_s = c.get<double>("duration_s");
    ph.swing_lift_m = c.get<double>("swing_lift_m", ph.swing_lift_m);
    ph.swing_spread_m = c.get<double>("swing_spread_m", ph.swing_spread_m);
    ph.trunk_l_offset_m = c.get<double>("trunk_l_offset_m", ph.trunk_l_offset_m);
    if (c.has("y_h")) {
      const YAML::Node kps = c.node("y_h");
      if (!kps.IsSequence()) c.fail("y_h", "must be a list of [t_s, value]");
      for (std::size_t k = 0; k < kps.size(); ++k) {
        const auto v = c.get_vector("y_h[" + std::to_string(k) + "]", 2);
        ph.y_h.push_back({v[0], v[1]});
      }
    }
    if (c.has("sine")) {
      ph.sine_amplitude = c.get<double>("sine.amplitude");
      ph.sine_frequency_hz = c.get<double>("sine.frequency_hz");
      ph.sine_start_s = c.get<double>("sine.start_s");
      ph.sine_end_s = c.get<double>("sine.end_s");
    }
    out.push_back(ph);
  }
  return out;
}

mg::LineWalkParams read_walk(const Config& cfg) {
  const Config c = cfg.child("walk");
  mg::LineWalkParams w;
  w.distance_m = c.get<double>("distance_m");
  w.step_m = c.get<double>("step_m", w.step_m);
  const std::string pair = c.get<std::string>("first_pair", "RF_LH");
  if (pair == "RF_LH") w.first_pair = hb::StancePair::RF_LH;
  else if (pair == "LF_RH") w.first_pair = hb::StancePair::LF_RH;
  else c.fail("first_pair", "must be RF_LH or LF_RH");
  w.foot_x_base[0] = c.get<double>("foot_x_base.front", w.foot_x_base[0]);
  w.foot_x_base[1] = c.get<double>("foot_x_base.hind", w.foot_x_base[1]);
  w.lateral_offset_m = c.get<double>("lateral_offset_m", w.lateral_offset_m);
  w.max_lateral_correction_m = c.get<double>("max_lateral_correction_m", w.max_lateral_correction_m);
  w.max_foothold_offset_m = c.get<double>("max_foothold_offset_m", w.max_foothold_offset_m);
  if (!(w.max_foothold_offset_m >= w.lateral_offset_m)) c.fail("max_foothold_offset_m", "must be at least lateral_offset_m");
  w.min_stagger_m = c.get<double>("min_stagger_m", w.min_stagger_m);
  w.full_stance_s = c.get<double>("full_stance.duration_s", w.full_stance_s);
  w.hold_depth_m = c.get<double>("full_stance.hold_depth_m", w.hold_depth_m);
  w.lift_off_s = c.get<double>("lift_off.duration_s", w.lift_off_s);
  w.lift_m = c.get<double>("lift_off.lift_m", w.lift_m);
  w.spread_m = c.get<double>("lift_off.spread_m", w.spread_m);
  w.hold_heading = c.get<bool>("heading.hold", w.hold_heading);
  w.stance_yaw_rad = c.get<double>("heading.stance_yaw_rad", w.stance_yaw_rad);
  w.spread_when_clear = c.get<bool>("lift_off.spread_when_clear", w.spread_when_clear);
  w.balanced_max_L = c.get<double>("balanced.max_L", w.balanced_max_L);
  w.balanced_max_Ld = c.get<double>("balanced.max_L_dot", w.balanced_max_Ld);
  w.balanced_max_d_m = c.get<double>("balanced.max_com_line_distance_m", w.balanced_max_d_m);
  w.balanced_hold_s = c.get<double>("balanced.hold_s", w.balanced_hold_s);
  w.balanced_timeout_s = c.get<double>("balanced.timeout_s", w.balanced_timeout_s);
  w.move_s = c.get<double>("move_along_line.duration_s", w.move_s);
  w.position_tolerance_m = c.get<double>("move_along_line.tolerance_m", w.position_tolerance_m);
  w.position_timeout_s = c.get<double>("move_along_line.timeout_s", w.position_timeout_s);
  w.balanced_before_intersection = c.get<bool>("move_along_line.wait_balanced", w.balanced_before_intersection);
  w.balanced_before_lift_off = c.get<bool>("align.wait_balanced", w.balanced_before_lift_off);
  w.settled_max_L = c.get<double>("settled.max_L", w.settled_max_L);
  w.settled_max_Ld = c.get<double>("settled.max_L_dot", w.settled_max_Ld);
  w.settled_max_external_moment = c.get<double>("settled.max_external_moment", w.settled_max_external_moment);
  w.intersection_s = c.get<double>("line_intersection.duration_s", w.intersection_s);
  w.clearance_m = c.get<double>("line_intersection.clearance_m", w.clearance_m);
  w.pass_wide = c.get<bool>("line_intersection.pass_wide", w.pass_wide);
  w.touch_down_s = c.get<double>("touch_down.duration_s", w.touch_down_s);
  w.touch_down_depth_m = c.get<double>("touch_down.depth_m", w.touch_down_depth_m);
  w.touch_down_timeout_s = c.get<double>("touch_down.timeout_s", w.touch_down_timeout_s);
  w.touch_down_hold_depth_m = c.get<double>("touch_down.hold_depth_m", w.touch_down_hold_depth_m);
  w.align_s = c.get<double>("align.duration_s", w.align_s);
  w.align_max_shift_m = c.get<double>("align.max_shift_m", w.align_max_shift_m);
  return w;
}

int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hm::Model> model = hyq::runtime::load_robot_model(cfg);
  mg::MotionParams params;
  params.preview_dt_s = cfg.get<double>("preview.dt_s", params.preview_dt_s);
  params.preview_samples = cfg.get<int>("preview.samples", params.preview_samples);
  // one of the two motion sources: the scripted phases or the line walk
  std::optional<mg::MotionGenerator> gen;
  std::optional<mg::LineWalk> walk;
  if (cfg.has("walk") == cfg.has("phases")) cfg.fail("walk", "give either `phases` or `walk`");
  try {
    if (cfg.has("walk")) walk.emplace(*model, read_walk(cfg), params);
    else gen.emplace(*model, read_phases(cfg), params);
  } catch (const std::invalid_argument& e) {
    throw hyq::runtime::StartupError(cfg.origin() + ": " + e.what());
  }

  const double lockstep_wait_s = cfg.get<double>("lockstep_wait_s", 0.2);
  if (lockstep_wait_s < 0) cfg.fail("lockstep_wait_s", "must not be negative");
  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  hyq::runtime::Reader<hyq::msg::BalancerStatePubSubType> state_reader{
      p.reader_for<hyq::msg::BalancerStatePubSubType>(topic::balancer_state)};
  auto writer = p.make_writer<hyq::msg::MotionCommandPubSubType>(topic::motion_command);
  auto& st = p.status();
  const auto c_mismatch = st.add_counter("state_stamp_mismatch");
  const auto c_ik = st.add_counter("ik_failures");
  const auto c_phase = st.add_counter("phase");
  const auto c_walk_steps = st.add_counter("walk_steps");
  const auto c_walk_timeouts = st.add_counter("walk_event_timeouts");
  const auto c_walk_align_clamped = st.add_counter("walk_align_clamped");
  const auto c_repeated = st.add_counter("repeated_commands");
  const auto c_early_dropped = st.add_counter("early_inputs_dropped");
  st.set_state(ProcessState::waiting, "waiting for the balancer");

  // Each balancer state is answered with the base and joint states of its
  // stamp: in lockstep they are waited for, so the walk sees the same inputs
  // whatever the delivery timing. This process lags the balancer, so the
  // states of the balancer's next step may already be here: they wait.
  hyq::runtime::StepLoop loop(p, lockstep_wait_s);
  hyq::runtime::StampedInput<hyq::msg::BaseStatePubSubType> base_state("base state", p, topic::base_state,
                                                                        c_early_dropped);
  hyq::runtime::StampedInput<hyq::msg::JointStatePubSubType> joint_state("joint state", p, topic::joint_state,
                                                                          c_early_dropped);
  loop.add(base_state);
  loop.add(joint_state);

  hyq::msg::BalancerState bstate;
  hyq::msg::MotionCommand cmd;
  bool lockstep = false;
  int last_phase = -1;
  mg::WalkInput in;  // a MotionInput with the walk's extra inputs
  std::optional<std::uint64_t> t0;

  // Every balancer state is answered: until the estimator has first
  // converged with "no stance" (the balancer holds the posture), so that in
  // lockstep the balancer knows a command answers each of its states from
  // the first one on.
  auto write_idle = [&](std::uint64_t stamp) {
    cmd = hyq::msg::MotionCommand{};
    cmd.header().stamp_ns(stamp);
    cmd.header().session_id(loop.session());
    cmd.mode(hyq::msg::MOTION_FULL_STANCE);
    cmd.stance_pair(hyq::msg::STANCE_NONE);
    writer.write(cmd);
  };
  state_reader.on_data([&] {
    while (state_reader.take(bstate)) {
      const std::uint64_t stamp = bstate.header().stamp_ns();
      loop.on_session(bstate.header().session_id(), stamp, lockstep);
      loop.take(stamp);
      if (joint_state.has()) lockstep = joint_state.latest().lockstep();
      loop.wait_due(stamp, lockstep);
      const bool have_bs = base_state.has(), have_js = joint_state.has();
      const hyq::msg::BaseState& bs = base_state.latest();
      const hyq::msg::JointState& js = joint_state.latest();
      if (!have_bs || !have_js || !bs.converged()) {
        if (!t0) {
          write_idle(stamp);
        } else {
          // inputs lost mid-motion (an estimator re-initialising or swapped):
          // the last command again, so the balancer repeats its last
          // reference rather than drop to full stance with legs in the air
          cmd.header().stamp_ns(stamp);
          cmd.header().session_id(loop.session());
          writer.write(cmd);
          st.increment(c_repeated);
        }
        continue;
      }
      if (bs.header().stamp_ns() != stamp || js.header().stamp_ns() != stamp) st.increment(c_mismatch);
      const std::uint64_t w0 = hyq::runtime::wall_ns();
      if (!t0) t0 = stamp;
      in.t_s = static_cast<double>(stamp - *t0) * 1e-9;
      const Eigen::Quaterniond o(bs.orientation()[0], bs.orientation()[1], bs.orientation()[2], bs.orientation()[3]);
      in.q = hm::makeConfiguration(Eigen::Vector3d(bs.position()[0], bs.position()[1], bs.position()[2]), o,
                                   Eigen::Map<const hm::JointVector>(js.q().data()));
      for (int f = 0; f < 4; ++f)
        in.feet_world[f] = Eigen::Vector3d(bs.feet_position_world()[3 * f], bs.feet_position_world()[3 * f + 1],
                                           bs.feet_position_world()[3 * f + 2]);
      const mg::MotionOutput* out = nullptr;
      if (walk) {
        for (int f = 0; f < 4; ++f) in.contact[f] = bs.contact()[f];
        in.com_world = Eigen::Vector3d(bs.com_position()[0], bs.com_position()[1], bs.com_position()[2]);
        in.base_linear_velocity =
            Eigen::Vector3d(bs.linear_velocity()[0], bs.linear_velocity()[1], bs.linear_velocity()[2]);
        in.base_angular_velocity =
            Eigen::Vector3d(bs.angular_velocity()[0], bs.angular_velocity()[1], bs.angular_velocity()[2]);
        in.balancing = bstate.mode() == hyq::msg::BALANCER_BALANCE || bstate.mode() == hyq::msg::BALANCER_LIFT_OFF ||
                       bstate.mode() == hyq::msg::BALANCER_TOUCH_DOWN;
        in.L = bstate.L();
        in.L_dot = bstate.Ld();
        in.com_line_distance = bstate.com_line_distance();
        in.external_moment = bstate.external_moment();
        out = &walk->step(in);
        const mg::WalkCounters& wc = walk->counters();
        st.set(c_walk_steps, wc.steps);
        st.set(c_walk_timeouts, wc.balanced_timeouts + wc.position_timeouts + wc.touch_down_timeouts);
        st.set(c_walk_align_clamped, wc.align_clamped);
      } else {
        out = &gen->step(in);
      }
      const mg::MotionOutput& m = *out;
      if (m.ik_failed) st.increment(c_ik);
      cmd.header().stamp_ns(stamp);
      cmd.header().session_id(loop.session());
      cmd.mode(m.paper_mode);
      cmd.stance_pair(!m.balancing                            ? hyq::msg::STANCE_NONE
                      : m.pair == hb::StancePair::LF_RH ? hyq::msg::STANCE_LF_RH
                                                        : hyq::msg::STANCE_RF_LH);
      cmd.y_h_preview_dt(m.preview.dt);
      cmd.y_h_preview_len(static_cast<std::uint16_t>(m.balancing ? m.preview.count : 0));
      for (int i = 0; i < hb::kMaxPreviewSamples; ++i) cmd.y_h_preview()[i] = i < m.preview.count ? m.preview.y_d[i] : 0.0;
      for (int i = 0; i < hb::kNumMotion; ++i) {
        cmd.y_m_ref()[i] = m.y_m_ref[i];
        cmd.yd_m_ref()[i] = m.yd_m_ref[i];
        cmd.ydd_m_ff()[i] = m.ydd_m_ff[i];
      }
      writer.write(cmd);
      loop.stepped(stamp, w0);
      if (m.phase != last_phase) {
        last_phase = m.phase;
        st.set(c_phase, static_cast<std::uint64_t>(m.phase));
        const std::string detail = (walk ? std::string(mg::toString(walk->mode())) : std::string(mg::toString(m.kind))) +
                                   (m.balancing ? std::string(" ") + hb::toString(m.pair) : "") +
                                   (walk ? " (travelled " + std::to_string(walk->travelled_m()) + " m)" : "");
        st.set_state(ProcessState::running, detail);
        log.info("t = {:.3f} s: phase {} {}", stamp * 1e-9, m.phase, detail);
        if (walk && walk->mode() == mg::WalkMode::LineIntersection) {
          const auto& f = walk->footholds();
          log.info("footholds (world): ({:.4f}, {:.4f}, {:.4f}) ({:.4f}, {:.4f}, {:.4f})", f[0].x(), f[0].y(), f[0].z(),
                   f[1].x(), f[1].y(), f[1].z());
        }
      }
    }
  });
  p.wait_for_stop();
  state_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_motion_generator", argc, argv, {}, run); }
