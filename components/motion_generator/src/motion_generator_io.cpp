#include "motion_generator_io.hpp"

#include "hyq/model/configuration.hpp"
#include "hyq/runtime/eigen_msg.hpp"

namespace hyq::motion_generator::io {

namespace {
using hyq::runtime::Config;
namespace mg = hyq::motion_generator;
namespace hl = hyq::support_line;
namespace hm = hyq::model;
using hyq::runtime::to_vec3;

// The paper's modes are the IDL's MOTION_* constants, value for value.
using MM = hl::MotionMode;
constexpr bool same(MM m, std::uint8_t idl) { return static_cast<std::uint8_t>(m) == idl; }
static_assert(same(MM::FullStance, hyq::msg::MOTION_FULL_STANCE) && same(MM::LiftOff14, hyq::msg::MOTION_LIFT_OFF_14) &&
                  same(MM::MoveAlongLine23, hyq::msg::MOTION_MOVE_ALONG_LINE_23) &&
                  same(MM::LineIntersection14, hyq::msg::MOTION_LINE_INTERSECTION_14) &&
                  same(MM::TouchDown14, hyq::msg::MOTION_TOUCH_DOWN_14) &&
                  same(MM::LiftOff23, hyq::msg::MOTION_LIFT_OFF_23) &&
                  same(MM::MoveAlongLine14, hyq::msg::MOTION_MOVE_ALONG_LINE_14) &&
                  same(MM::LineIntersection23, hyq::msg::MOTION_LINE_INTERSECTION_23) &&
                  same(MM::TouchDown23, hyq::msg::MOTION_TOUCH_DOWN_23) &&
                  same(MM::Balance, hyq::msg::MOTION_BALANCE) && hl::kNumMotionModes == hyq::msg::MOTION_BALANCE + 1,
              "hyq::support_line::MotionMode and idl/MotionCommand.idl disagree");
}  // namespace

std::vector<mg::Phase> read_phases(const Config& cfg) {
  std::vector<mg::Phase> out;
  const YAML::Node list = cfg.node("phases");
  if (!list || !list.IsSequence() || list.size() == 0) cfg.fail("phases", "must be a non-empty list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Config c = cfg.child("phases[" + std::to_string(i) + "]");
    mg::Phase ph;
    const std::string kind = c.get<std::string>("kind");
    if (kind == "full_stance")
      ph.kind = mg::PhaseKind::FullStance;
    else if (kind == "lift_off")
      ph.kind = mg::PhaseKind::LiftOff;
    else if (kind == "balance")
      ph.kind = mg::PhaseKind::Balance;
    else if (kind == "touch_down")
      ph.kind = mg::PhaseKind::TouchDown;
    else
      c.fail("kind", "must be full_stance, lift_off, balance or touch_down");
    const std::string pair = c.get<std::string>("pair", "RF_LH");
    if (pair == "RF_LH")
      ph.pair = hl::StancePair::RF_LH;
    else if (pair == "LF_RH")
      ph.pair = hl::StancePair::LF_RH;
    else
      c.fail("pair", "must be RF_LH or LF_RH");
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
  if (pair == "RF_LH")
    w.first_pair = hl::StancePair::RF_LH;
  else if (pair == "LF_RH")
    w.first_pair = hl::StancePair::LF_RH;
  else
    c.fail("first_pair", "must be RF_LH or LF_RH");
  w.foot_x_base[0] = c.get<double>("foot_x_base.front", w.foot_x_base[0]);
  w.foot_x_base[1] = c.get<double>("foot_x_base.hind", w.foot_x_base[1]);
  w.lateral_offset_m = c.get<double>("lateral_offset_m", w.lateral_offset_m);
  w.max_lateral_correction_m = c.get<double>("max_lateral_correction_m", w.max_lateral_correction_m);
  w.max_foothold_offset_m = c.get<double>("max_foothold_offset_m", w.max_foothold_offset_m);
  if (!(w.max_foothold_offset_m >= w.lateral_offset_m))
    c.fail("max_foothold_offset_m", "must be at least lateral_offset_m");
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

void fill_posture(const hyq::msg::BaseState& bs, const hyq::msg::JointState& js, MotionInput& in) {
  in.q = hm::make_configuration(to_vec3(bs.position()), hyq::runtime::to_quaternion(bs.orientation()),
                                hyq::runtime::to_vector<12>(js.q()));
  for (std::size_t f = 0; f < 4; ++f) in.feet_world[f] = to_vec3(bs.feet_position_world(), 3 * f);
}

void fill_walk_inputs(const hyq::msg::BaseState& bs, const hyq::msg::BalancerState& b, WalkInput& in) {
  for (std::size_t f = 0; f < 4; ++f) in.contact[f] = bs.contact()[f];
  in.com_world = to_vec3(bs.com_position());
  in.base_linear_velocity = to_vec3(bs.linear_velocity());
  in.base_angular_velocity = to_vec3(bs.angular_velocity());
  in.balancing = b.mode() == hyq::msg::BALANCER_BALANCE || b.mode() == hyq::msg::BALANCER_LIFT_OFF ||
                 b.mode() == hyq::msg::BALANCER_TOUCH_DOWN;
  in.L = b.L();
  in.L_dot = b.Ld();
  in.com_line_distance = b.com_line_distance();
  in.external_moment = b.external_moment();
}

void fill_command(const MotionOutput& m, hyq::msg::MotionCommand& cmd) {
  cmd.mode(static_cast<std::uint8_t>(m.paper_mode));
  cmd.stance_pair(!m.balancing                      ? hyq::msg::STANCE_NONE
                  : m.pair == hl::StancePair::LF_RH ? hyq::msg::STANCE_LF_RH
                                                    : hyq::msg::STANCE_RF_LH);
  cmd.y_h_preview_dt(m.preview.dt);
  cmd.y_h_preview_len(static_cast<std::uint16_t>(m.balancing ? m.preview.count : 0));
  for (int i = 0; i < hl::kMaxPreviewSamples; ++i) cmd.y_h_preview()[i] = i < m.preview.count ? m.preview.y_d[i] : 0.0;
  hyq::runtime::put(cmd.y_m_ref(), m.y_m_ref);
  hyq::runtime::put(cmd.yd_m_ref(), m.yd_m_ref);
  hyq::runtime::put(cmd.ydd_m_ff(), m.ydd_m_ff);
}

}  // namespace hyq::motion_generator::io
