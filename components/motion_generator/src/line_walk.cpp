#include "hyq/motion_generator/line_walk.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hyq/motion_generator/quintic.hpp"

namespace hyq::motion_generator {
namespace {
// The late part of a path (the lift-off's spread) waits until the foot is off
// the ground: a foot that moves out while it still carries load slides over
// the bridge's edge, and an old stance leg keeps its foot down for a few
// tenths of a second of the lift-off while the load moves over. It starts once
// the rest is kLateStart done, the foot has been out of contact for three
// samples and is kLateClearance above where it started (an unloaded foot
// still touching reads as no contact), and takes kLateFraction of the path's
// duration (quintic in time: no jump of the feedforward acceleration).
constexpr double kLateStart = 0.3;
constexpr double kLateClearance = 0.01;
constexpr double kLateFraction = 0.5;

hl::StancePair other(hl::StancePair p) {
  return p == hl::StancePair::RF_LH ? hl::StancePair::LF_RH : hl::StancePair::RF_LH;
}

bool is_left(hm::Leg leg) { return leg == hm::Leg::LF || leg == hm::Leg::LH; }
bool is_front(hm::Leg leg) { return leg == hm::Leg::LF || leg == hm::Leg::RF; }

// The paper's mode of a walk mode on a stance pair: RF_LH stance = the "14" legs swing.
hl::MotionMode paper_mode(WalkMode m, hl::StancePair pair) {
  using MM = hl::MotionMode;
  const bool lifts14 = pair == hl::StancePair::RF_LH;
  switch (m) {
    case WalkMode::LiftOff:
      return lifts14 ? MM::LiftOff14 : MM::LiftOff23;
    case WalkMode::MoveAlongLine:
      return lifts14 ? MM::MoveAlongLine23 : MM::MoveAlongLine14;
    case WalkMode::LineIntersection:
      return lifts14 ? MM::LineIntersection14 : MM::LineIntersection23;
    case WalkMode::TouchDown:
      return lifts14 ? MM::TouchDown14 : MM::TouchDown23;
    default:
      return MM::FullStance;
  }
}

PhaseKind phase_kind(WalkMode m) {
  switch (m) {
    case WalkMode::LiftOff:
      return PhaseKind::LiftOff;
    case WalkMode::MoveAlongLine:
    case WalkMode::LineIntersection:
      return PhaseKind::Balance;
    case WalkMode::TouchDown:
      return PhaseKind::TouchDown;
    default:
      return PhaseKind::FullStance;
  }
}

}  // namespace

const char* to_string(WalkMode m) {
  switch (m) {
    case WalkMode::FullStance:
      return "full_stance";
    case WalkMode::LiftOff:
      return "lift_off";
    case WalkMode::MoveAlongLine:
      return "move_along_line";
    case WalkMode::LineIntersection:
      return "line_intersection";
    case WalkMode::TouchDown:
      return "touch_down";
    case WalkMode::Done:
      return "done";
  }
  return "?";
}

LineWalk::LineWalk(const hm::Model& model, const LineWalkParams& params, const MotionParams& preview)
    : model_(model), data_(model), p_(params), preview_(preview), pair_(params.first_pair) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string(name) + " must be positive");
  };
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string(name) + " must not be negative");
  };
  non_negative(p_.distance_m, "distance_m");
  positive(p_.step_m, "step_m");
  positive(p_.full_stance_s, "full_stance_s");
  positive(p_.lift_off_s, "lift_off_s");
  positive(p_.move_s, "move_s");
  positive(p_.intersection_s, "intersection_s");
  positive(p_.touch_down_s, "touch_down_s");
  non_negative(p_.touch_down_timeout_s, "touch_down_timeout_s");
  non_negative(p_.lift_m, "lift_m");
  non_negative(p_.spread_m, "spread_m");
  non_negative(p_.clearance_m, "clearance_m");
  non_negative(p_.touch_down_depth_m, "touch_down_depth_m");
  if (!std::isfinite(p_.touch_down_hold_depth_m)) throw std::invalid_argument("touch_down.hold_depth_m must be finite");
  non_negative(p_.lateral_offset_m, "lateral_offset_m");
  non_negative(p_.max_lateral_correction_m, "max_lateral_correction_m");
  non_negative(p_.align_s, "align.duration_s");
  non_negative(p_.align_max_shift_m, "align.max_shift_m");
  positive(p_.balanced_max_L, "balanced.max_L");
  positive(p_.balanced_max_Ld, "balanced.max_L_dot");
  positive(p_.balanced_max_d_m, "balanced.max_com_line_distance_m");
  non_negative(p_.balanced_hold_s, "balanced.hold_s");
  non_negative(p_.balanced_timeout_s, "balanced.timeout_s");
  positive(p_.settled_max_L, "settled.max_L");
  positive(p_.settled_max_Ld, "settled.max_L_dot");
  non_negative(p_.settled_max_external_moment, "settled.max_external_moment");
  non_negative(p_.max_foothold_offset_m, "max_foothold_offset_m");
  non_negative(p_.min_stagger_m, "min_stagger_m");
  if (p_.spread_when_clear && p_.spread_m > 0.0 && !(p_.lift_m > kLateClearance))
    throw std::invalid_argument(
        "lift_off.lift_m must exceed 1 cm when the feet spread (the spread waits for that clearance)");
  positive(p_.position_tolerance_m, "position_tolerance_m");
  non_negative(p_.position_timeout_s, "position_timeout_s");
  if (!(p_.foot_x_base[0] > p_.foot_x_base[1]))
    throw std::invalid_argument("foot_x_base: the front feet's x must be ahead of the hind feet's");
  if (p_.step_m / 2 >= p_.foot_x_base[0] - p_.foot_x_base[1])
    throw std::invalid_argument("step_m is too long for foot_x_base: front and hind feet would cross");
  if (preview_.preview_samples < 1 || preview_.preview_samples > hl::kMaxPreviewSamples || !(preview_.preview_dt_s > 0))
    throw std::invalid_argument("preview: 1 to 128 samples and a positive dt");
  out_.preview.dt = preview_.preview_dt_s;
  out_.preview.count = preview_.preview_samples;
}

Eigen::Vector3d LineWalk::to_walk_frame(const Eigen::Vector3d& p_world) const {
  return walk_R_.transpose() * (p_world - walk_origin_);
}

bool LineWalk::balanced(const WalkInput& in, double dt, bool settled) {
  const double max_L = settled ? p_.settled_max_L : p_.balanced_max_L;
  const double max_Ld = settled ? p_.settled_max_Ld : p_.balanced_max_Ld;
  const bool unpushed = !settled || !(p_.settled_max_external_moment > 0.0) ||
                        std::abs(in.external_moment) < p_.settled_max_external_moment;
  const bool now = in.balancing && std::abs(in.L) < max_L && std::abs(in.L_dot) < max_Ld &&
                   std::abs(in.com_line_distance) < p_.balanced_max_d_m && unpushed;
  balanced_for_ = now ? balanced_for_ + dt : 0.0;
  return now && balanced_for_ >= p_.balanced_hold_s;
}

hl::VirtualVector LineWalk::level_chart(const WalkInput& in, const hl::SupportLine& line, double world_yaw) const {
  const hm::ConfigVector q_level =
      hm::make_configuration(in.q.head<3>(), Eigen::Quaterniond(Eigen::AngleAxisd(world_yaw, Eigen::Vector3d::UnitZ())),
                             hm::joint_positions(in.q));
  return hl::virtual_coordinates(line, pair_, q_level);
}

double LineWalk::walk_heading_yaw(const WalkInput& in) const {
  const hl::StanceLegs legs = hl::stance_legs(pair_);
  const auto line =
      hl::make_support_line(in.feet_world[hm::leg_index(legs.front)], in.feet_world[hm::leg_index(legs.hind)]);
  return level_chart(in, line, std::atan2(walk_R_(1, 0), walk_R_(0, 0)))[hl::kYm + hl::kMyaw];
}

void LineWalk::latch(const WalkInput& in, double lift_m, double spread_m, bool turn) {
  const hl::StanceLegs legs = hl::stance_legs(pair_);
  const auto line =
      hl::make_support_line(in.feet_world[hm::leg_index(legs.front)], in.feet_world[hm::leg_index(legs.hind)]);
  const hl::VirtualVector y = hl::virtual_coordinates(line, pair_, in.q);
  const bool first = !y_lift_valid_;
  // the trunk's height and pitch of the first lift-off are the walk's: later
  // lift-offs return to them (no drift from cycle to cycle)
  if (first) {
    l_nominal_ = y[hl::kYm + hl::kMl];
    pitch_nominal_ = y[hl::kYm + hl::kMpitch];
    y_lift_valid_ = true;
  }
  y_lift_ = y;
  // y_h goes to the value of a level trunk (about the line), not the one it
  // happens to have: re-latching the measured y_h at every lift-off let the
  // trunk's roll random-walk from step to step into the HAA limits
  // The trunk's heading: the walk's, turned by stance_yaw towards the stance
  // pair (the stance hips come closer to their feet on the line, which buys
  // their HAA room from the adduction stop). Re-latching the measured yaw at
  // every lift-off let the heading drift from step to step, and a drift of
  // 0.04 rad costs one pair's HAA 0.026 rad.
  const double yaw_now = std::atan2(R_(1, 0), R_(0, 0));
  double yaw_target = yaw_now;
  turn = turn && p_.hold_heading;
  if (turn) {
    const double walk_yaw = std::atan2(walk_R_(1, 0), walk_R_(0, 0));
    // RF_LH: the front right and hind left hips move to the line with a positive (left) turn
    yaw_target = walk_yaw + (pair_ == hl::StancePair::RF_LH ? 1.0 : -1.0) * p_.stance_yaw_rad;
  }
  {
    const hl::VirtualVector y_level = level_chart(in, line, yaw_target);
    y_h_level_ = y_level[hl::kYh];
    y_yaw_target_ = y_level[hl::kYm + hl::kMyaw];
  }
  latch_t_ = in.t_s;
  y_m_from_ = y.tail<hl::kNumMotion>();
  y_m_to_ = y_m_from_;
  // (the turn itself waits for the MoveAlongLine: during the lift-off the
  // swing feet, on base-frame paths, would turn with the trunk while down)
  turn_pending_ = turn;
  y_m_to_[hl::kMl] = l_nominal_;
  y_m_to_[hl::kMpitch] = pitch_nominal_;
  surface_z_ = 0.5 * (line.foot_front.z() + line.foot_hind.z());
  const Eigen::Matrix3d& R = R_;
  const Eigen::Vector3d lateral_base = R.transpose() * walk_R_.col(1);
  const Eigen::Vector3d up_base = R.transpose() * Eigen::Vector3d::UnitZ();
  for (int j = 0; j < 2; ++j) {
    const hm::Leg leg = legs.swing[j];
    const Eigen::Vector3d q_leg = hm::joint_positions(in.q).segment<3>(3 * hm::leg_index(leg));
    swing_q_[j] = q_leg;
    swing_[j].p0 = hm::leg_forward_kinematics(model_, leg, q_leg);
    // up first, out once clear of the ground: a foot that spreads while it
    // still carries load slides outwards on the top (over its edge)
    swing_[j].late = p_.spread_when_clear ? Eigen::Vector3d((is_left(leg) ? 1.0 : -1.0) * spread_m * lateral_base)
                                          : Eigen::Vector3d::Zero();
    swing_[j].late_g = 0.0;
    swing_[j].late_t0 = -1.0;
    swing_[j].across.setZero();
    swing_[j].free_steps = 0;
    swing_[j].start_z = in.feet_world[hm::leg_index(leg)].z();
    swing_[j].p1 = swing_[j].p0 + lift_m * up_base + (is_left(leg) ? 1.0 : -1.0) * spread_m * lateral_base;
    swing_[j].world = false;
    swing_[j].frozen = false;
  }
}

double align_shift(const Eigen::Vector3d& stance_front, const Eigen::Vector3d& stance_hind,
                   const Eigen::Vector3d& new_front, const Eigen::Vector3d& new_hind, const Eigen::Vector3d& com,
                   double max_shift, bool* clamped) {
  const Eigen::Vector2d h0 = stance_hind.head<2>(), h1 = new_hind.head<2>();
  const Eigen::Vector2d a0 = (stance_front.head<2>() - h0).normalized();
  const Eigen::Vector2d a1 = (new_front.head<2>() - h1).normalized();
  const Eigen::Vector2d n1(-a1.y(), a1.x());                       // up x a1
  const Eigen::Vector2d p = h0 + a0 * a0.dot(com.head<2>() - h0);  // the CoM on the stance line
  const double d = n1.dot(p - h1);                                 // its distance across the new line
  const double k = a0.dot(n1);  // that distance's change per metre along the stance line
  double shift = 0.0;
  bool cut = false;
  if (std::abs(k) < 0.02) {
    cut = std::abs(d) > 1e-4;
  } else {
    shift = -d / k;
    cut = std::abs(shift) > max_shift;
    shift = std::clamp(shift, -max_shift, max_shift);
  }
  if (clamped) *clamped = cut;
  return shift;
}

void LineWalk::plan_footholds(const WalkInput& in) {
  const hl::StanceLegs legs = hl::stance_legs(pair_);
  const Eigen::Matrix3d& R = R_;
  const Eigen::Vector3d base = in.q.head<3>();
  // along the line: step/2 ahead of the nominal x (base frame), in the walk frame
  std::array<Eigen::Vector3d, 2> w;
  for (int j = 0; j < 2; ++j) {
    const hm::Leg leg = legs.swing[j];
    Eigen::Vector3d p = hm::leg_forward_kinematics(model_, leg, swing_q_[j]);
    p.x() = p_.foot_x_base[is_front(leg) ? 0 : 1] + 0.5 * p_.step_m;
    w[j] = to_walk_frame(R * p + base);
    w[j].y() = (is_left(leg) ? 1.0 : -1.0) * p_.lateral_offset_m;
    // ahead of the stance foot of its end (front: the other front foot)
    const hm::Leg beside = is_front(leg) ? legs.front : legs.hind;
    w[j].x() = std::max(w[j].x(), to_walk_frame(in.feet_world[hm::leg_index(beside)]).x() + p_.min_stagger_m);
  }
  // across: shift both so that the line through them passes under the CoM
  // as it will be once the swing legs are there. The swing legs' own step
  // moves the CoM forward (~4 cm for a 0.2 m step); the balancer keeps it on
  // the stance line, so that shift goes along the line, and where the lines
  // cross at a few degrees it would leave the CoM mm off the new one.
  hm::ConfigVector q_there = in.q;
  for (int j = 0; j < 2; ++j) {
    const hm::Leg leg = legs.swing[j];
    Eigen::Vector3d world = walk_R_ * w[j] + walk_origin_;
    world.z() = surface_z_;
    const auto ik = hm::leg_inverse_kinematics(model_, leg, R.transpose() * (world - base), swing_q_[j]);
    if (ik.ok()) q_there.segment<3>(hm::q_index_of_joint(3 * hm::leg_index(leg))) = ik.q;
  }
  hm::compute_center_of_mass(model_, data_, in.q);
  const Eigen::Vector3d com_now = data_.com;
  hm::compute_center_of_mass(model_, data_, q_there);
  const Eigen::Vector3d a =
      (in.feet_world[hm::leg_index(legs.front)] - in.feet_world[hm::leg_index(legs.hind)]).normalized();
  const Eigen::Vector3d c = to_walk_frame(in.com_world + a * a.dot(data_.com - com_now));
  // The front foothold stays at its place on the walk's line and the hind one
  // moves (within max_lateral_correction_m) to put the line under the CoM:
  // moving along that line then takes the CoM back towards the walk's line.
  // (Shifting both feet would let the CoM, and the feet with it, random-walk
  // off the line from step to step.)
  const double dx_c = c.x() - w[0].x();
  if (std::abs(dx_c) > 1e-3) {
    const double y_hind = w[0].y() + (c.y() - w[0].y()) * (w[1].x() - w[0].x()) / dx_c;
    w[1].y() += std::clamp(y_hind - w[1].y(), -p_.max_lateral_correction_m, p_.max_lateral_correction_m);
  }
  // and never so far out that a landing error puts the foot over the edge
  w[1].y() = std::clamp(w[1].y(), -p_.max_foothold_offset_m, p_.max_foothold_offset_m);
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector3d world = walk_R_ * w[j] + walk_origin_;
    world.z() = surface_z_;
    foothold_[j] = world;
    // in the world frame: the foothold is reached whatever the trunk's sway
    // (the paper's kinematic adjustment)
    swing_[j].p0 = R * hm::leg_forward_kinematics(model_, legs.swing[j], swing_q_[j]) + base;
    swing_[j].p1 = world + Eigen::Vector3d(0, 0, p_.clearance_m);
    // in across the walk late, once past the other foot of its end (their
    // lower legs, 4 cm thick, pass 3-5 cm apart on a straight path); a foot
    // that has to move out goes straight
    const Eigen::Vector3d outward = (is_left(legs.swing[j]) ? 1.0 : -1.0) * walk_R_.col(1);
    const double out = outward.dot(swing_[j].p1 - swing_[j].p0);
    swing_[j].across = p_.pass_wide && out < 0.0 ? Eigen::Vector3d(out * outward) : Eigen::Vector3d::Zero();
    swing_[j].late.setZero();
    swing_[j].late_g = 1.0;
    swing_[j].world = true;
    swing_[j].frozen = false;
  }
}

bool LineWalk::spread_done() const {
  for (const SwingPath& path : swing_)
    if (!path.late.isZero() && path.late_g < 1.0) return false;
  return true;
}

Eigen::Vector3d LineWalk::path_point(const SwingPath& path, const WalkInput& in, double s) const {
  const Eigen::Vector3d p =
      path.p0 + (path.p1 - path.p0 - path.late - path.across) * s + path.late * path.late_g + path.across * (s * s * s);
  if (!path.world) return p;
  const Eigen::Matrix3d& R = R_;
  return R.transpose() * (p - in.q.head<3>());
}

void LineWalk::hold(int j, const WalkInput& in, const Eigen::Vector3d& p_base, double depth_m) {
  const Eigen::Matrix3d& R = R_;
  swing_[j].p_world = R * p_base + in.q.head<3>() - Eigen::Vector3d(0, 0, depth_m);
  swing_[j].frozen = true;
}

void LineWalk::enter(WalkMode m, const WalkInput& in) {
  mode_ = m;
  mode_start_ = in.t_s;
  balanced_for_ = 0.0;
  ++out_.phase;
  switch (m) {
    case WalkMode::FullStance: {
      // four feet in line are no support polygon: balanced on the first
      // pair from the start, the other two feet held where they stand
      // (pressed down by hold_depth_m, so that they keep some load)
      latch(in, 0.0, 0.0, false);
      for (int j = 0; j < 2; ++j) hold(j, in, swing_[j].p0, p_.hold_depth_m);
      break;
    }
    case WalkMode::Done:
      // the same at the end: the last stance pair balances, the feet just
      // put down stay where they stopped
      y_m_from_ = y_m_to_;
      for (int j = 0; j < 2; ++j)
        if (!swing_[j].frozen) hold(j, in, path_point(swing_[j], in, 1.0));
      break;
    case WalkMode::LiftOff:
      latch(in, p_.lift_m, p_.spread_m, true);
      break;
    case WalkMode::MoveAlongLine: {
      // the stance feet from where they are to foot_x_base - step/2
      const hl::StanceLegs legs = hl::stance_legs(pair_);
      double ahead = 0.0;
      for (const hm::Leg leg : {legs.front, legs.hind}) {
        const Eigen::Vector3d q_leg = hm::joint_positions(in.q).segment<3>(3 * hm::leg_index(leg));
        ahead += 0.5 * (hm::leg_forward_kinematics(model_, leg, q_leg).x() - p_.foot_x_base[is_front(leg) ? 0 : 1]);
      }
      const double remaining = std::max(0.0, p_.distance_m - travelled_);
      move_ = std::clamp(ahead + 0.5 * p_.step_m, 0.0, remaining);
      // no last step of less than a quarter step: this one goes the rest of the way
      if (remaining - move_ < 0.25 * p_.step_m) move_ = remaining;
      move_duration_ = p_.move_s * std::max(0.5, move_ / p_.step_m);
      y_m_from_ = y_m_to_;
      y_m_to_[hl::kMs] = y_m_from_[hl::kMs] + move_;
      if (turn_pending_) y_m_to_[hl::kMyaw] = y_yaw_target_;
      turn_pending_ = false;
      reached_ = false;
      break;
    }
    case WalkMode::LineIntersection:
      travelled_ += move_;
      y_m_from_ = y_m_to_;
      // the heading back to the walk's on the way to the footholds: the
      // turn that brought the stance hips to the line takes the landing
      // legs' hips away from it (their HAA would land near the stop)
      if (p_.hold_heading) y_m_to_[hl::kMyaw] = walk_heading_yaw(in);
      plan_footholds(in);
      break;
    case WalkMode::TouchDown:
      aligning_ = false;
      // straight down onto the foothold, in the world frame
      for (int j = 0; j < 2; ++j) {
        swing_[j].p0 = foothold_[j] + Eigen::Vector3d(0, 0, p_.clearance_m);
        swing_[j].p1 = foothold_[j] - Eigen::Vector3d(0, 0, p_.touch_down_depth_m);
        swing_[j].late.setZero();
        swing_[j].across.setZero();
        swing_[j].late_g = 1.0;
        swing_[j].world = true;
        swing_[j].frozen = false;
        contact_steps_[j] = 0;
      }
      break;
  }
}

// The swing legs' joint references along their base-frame paths: IK of the
// foot position, rates and feedforward accelerations through the leg
// Jacobian (J qd = pd; the J_dot qd term is left out: slow swing). A point
// fixed or moving in the world moves in the base frame with the trunk's
// twist too: pd_base = R^T (pd_world - v) - omega x p_base; without that term
// the foot lags the trunk's sway and lands several mm off its foothold.
void LineWalk::swing_reference(const WalkInput& in, double tau, double duration) {
  double s, ds, dds;
  quintic(tau, s, ds, dds);
  const hl::StanceLegs legs = hl::stance_legs(pair_);
  const Eigen::Matrix3d& R = R_;
  for (int j = 0; j < 2; ++j) {
    const hm::Leg leg = legs.swing[j];
    SwingPath& path = swing_[j];
    double late_gd = 0.0, late_gdd = 0.0;  // d/dt, d2/dt2 of late_g
    if (!path.late.isZero()) {
      path.free_steps = in.contact[hm::leg_index(leg)] ? 0 : path.free_steps + 1;
      const bool clear = in.feet_world[hm::leg_index(leg)].z() >= path.start_z + kLateClearance;
      if (path.late_t0 < 0.0 && s >= kLateStart && path.free_steps >= 3 && clear) path.late_t0 = in.t_s;
      if (path.late_t0 >= 0.0) {
        const double T = kLateFraction * duration;
        double dg, ddg;
        quintic((in.t_s - path.late_t0) / T, path.late_g, dg, ddg);
        late_gd = dg / T;
        late_gdd = ddg / (T * T);
      }
    }
    // a foot on the ground is held where it is in the world, whatever the
    // trunk does (the paper's kinematic adjustment): it is not dragged along
    const Eigen::Vector3d p =
        path.frozen ? Eigen::Vector3d(R.transpose() * (path.p_world - in.q.head<3>())) : path_point(path, in, s);
    const auto ik = hm::leg_inverse_kinematics(model_, leg, p, swing_q_[j]);
    if (ik.ok())
      swing_q_[j] = ik.q;
    else
      ++counters_.ik_failures;
    // the path's own rate and acceleration, in the base frame
    Eigen::Vector3d pd = Eigen::Vector3d::Zero(), pdd = Eigen::Vector3d::Zero();
    if (!path.frozen) {
      const Eigen::Vector3d d_all =
          path.world ? Eigen::Vector3d(R.transpose() * (path.p1 - path.p0)) : path.p1 - path.p0;
      const Eigen::Vector3d d_late = path.world ? Eigen::Vector3d(R.transpose() * path.late) : path.late;
      const Eigen::Vector3d d_across = path.world ? Eigen::Vector3d(R.transpose() * path.across) : path.across;
      // p = p0 + (d - late - across) s(tau) + late g(t) + across s(tau)^3
      const double sd = ds / duration, sdd = dds / (duration * duration);
      pd = (d_all - d_late - d_across) * sd + d_late * late_gd + d_across * (3.0 * s * s * sd);
      pdd = (d_all - d_late - d_across) * sdd + d_late * late_gdd + d_across * (6.0 * s * sd * sd + 3.0 * s * s * sdd);
    }
    if (path.world && !path.frozen) pd -= R.transpose() * in.base_linear_velocity + in.base_angular_velocity.cross(p);
    Eigen::Vector3d qd = Eigen::Vector3d::Zero(), qdd = Eigen::Vector3d::Zero();
    const hm::LegJacobian lj = hm::leg_jacobian(model_, leg, swing_q_[j]);
    if (lj.inverse_condition > 1e-3) {
      const Eigen::Matrix3d Jinv = lj.J.inverse();
      qd = Jinv * pd;
      qdd = Jinv * pdd;
    }
    out_.y_m_ref.segment<3>(hl::kMswing + 3 * j) = swing_q_[j];
    out_.yd_m_ref.segment<3>(hl::kMswing + 3 * j) = qd;
    out_.ydd_m_ff.segment<3>(hl::kMswing + 3 * j) = qdd;
  }
}

const MotionOutput& LineWalk::step(const WalkInput& in) {
  R_ = hm::base_quaternion(in.q).normalized().toRotationMatrix();
  if (!started_) {
    started_ = true;
    out_.phase = -1;
    // the walk's frame: heading of the trunk, origin at the feet's centre
    const Eigen::Matrix3d& R = R_;
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    walk_R_ = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    walk_origin_.setZero();
    for (const auto& f : in.feet_world) walk_origin_ += 0.25 * f;
    walk_origin_.z() = 0.0;
    last_t_ = in.t_s;
    enter(WalkMode::FullStance, in);
  }
  const double dt = std::max(0.0, in.t_s - last_t_);
  last_t_ = in.t_s;
  const double t = in.t_s - mode_start_;

  events(in, dt, t);
  write_output(in);
  return out_;
}

// The events of the paper's Fig. 3 (balanced, position reached, contact
// made) that end the current mode.
void LineWalk::events(const WalkInput& in, double dt, double t) {
  switch (mode_) {
    case WalkMode::FullStance:
      if (t >= p_.full_stance_s) enter(p_.distance_m > 0.0 ? WalkMode::LiftOff : WalkMode::Done, in);
      break;
    case WalkMode::LiftOff:
      if (t >= p_.lift_off_s) {
        if (balanced(in, dt) && spread_done()) {
          enter(WalkMode::MoveAlongLine, in);
        } else if (t >= p_.lift_off_s + p_.balanced_timeout_s) {
          ++counters_.balanced_timeouts;
          enter(WalkMode::MoveAlongLine, in);
        }
      }
      break;
    case WalkMode::MoveAlongLine:
      move_along_line_events(in, dt, t);
      break;
    case WalkMode::LineIntersection:
      if (t >= p_.intersection_s) enter(WalkMode::TouchDown, in);
      break;
    case WalkMode::TouchDown:
      touch_down_events(in, dt, t);
      break;
    case WalkMode::Done:
      break;
  }
}

void LineWalk::move_along_line_events(const WalkInput& in, double dt, double t) {
  if (t >= move_duration_) {
    const hl::StanceLegs legs = hl::stance_legs(pair_);
    const auto line =
        hl::make_support_line(in.feet_world[hm::leg_index(legs.front)], in.feet_world[hm::leg_index(legs.hind)]);
    const double s = hl::virtual_coordinates(line, pair_, in.q)[hl::kYm + hl::kMs];
    // once reached, only the balance wait's timeout applies (a push may
    // take the trunk out of the tolerance again while it waits)
    reached_ = reached_ || std::abs(s - y_m_to_[hl::kMs]) < p_.position_tolerance_m;
    const bool reached = reached_;
    // and balanced, when asked: the swing feet go to their footholds in
    // the world frame, so a hip swing under way (a push) would be
    // undone by the swing legs' HAA, up to their stops
    const bool steady = !p_.balanced_before_intersection || balanced(in, dt, true);
    if (reached && steady) {
      enter(WalkMode::LineIntersection, in);
    } else if (reached && t >= move_duration_ + p_.balanced_timeout_s) {
      ++counters_.balanced_timeouts;
      enter(WalkMode::LineIntersection, in);
    } else if (!reached && t >= move_duration_ + p_.position_timeout_s) {
      ++counters_.position_timeouts;
      enter(WalkMode::LineIntersection, in);
    }
  }
}

// The swing feet stop where they touch; once both have landed the trunk
// aligns on four feet (or the next pair lifts off at once).
void LineWalk::touch_down_events(const WalkInput& in, double dt, double t) {
  const hl::StanceLegs legs = hl::stance_legs(pair_);
  double s, ds, dds;
  quintic(t / p_.touch_down_s, s, ds, dds);
  for (int j = 0; j < 2; ++j) {
    contact_steps_[j] = in.contact[hm::leg_index(legs.swing[j])] ? contact_steps_[j] + 1 : 0;
    // a foot stops where its contact is made (three samples in a row):
    // pressed by a set depth below where it stands, or at its path point
    if (!swing_[j].frozen && contact_steps_[j] >= 3) {
      if (p_.touch_down_hold_depth_m >= 0.0) {
        const hm::Leg leg = legs.swing[j];
        const Eigen::Vector3d q_leg = hm::joint_positions(in.q).segment<3>(3 * hm::leg_index(leg));
        hold(j, in, hm::leg_forward_kinematics(model_, leg, q_leg), p_.touch_down_hold_depth_m);
      } else {
        hold(j, in, path_point(swing_[j], in, s));
      }
    }
  }
  const bool landed = swing_[0].frozen && swing_[1].frozen;
  const bool timeout = t >= p_.touch_down_s + p_.touch_down_timeout_s;
  if (aligning_) {
    // and balanced, when asked: a new pair that takes over during a
    // push's swing of the hip starts at its stop
    const double waited = in.t_s - align_start_ - p_.align_s;
    const bool steady = !p_.balanced_before_lift_off || balanced(in, dt, true);
    if (waited >= 0.0 && (steady || waited >= p_.balanced_timeout_s)) {
      if (!steady) ++counters_.balanced_timeouts;
      pair_ = other(pair_);
      enter(WalkMode::LiftOff, in);
    }
  } else if (landed || timeout) {
    if (!landed) ++counters_.touch_down_timeouts;
    ++counters_.steps;
    // done when what is left is within the position tolerance (no step for a few mm)
    if (travelled_ >= p_.distance_m - p_.position_tolerance_m) {
      enter(WalkMode::Done, in);
    } else if (p_.align_s > 0.0 && landed) {
      // on four feet: the trunk along the stance line to where the new
      // pair's line crosses it (the feet where the estimator has them)
      const hl::StanceLegs now = hl::stance_legs(pair_), next = hl::stance_legs(other(pair_));
      bool clamped = false;
      const double shift =
          align_shift(in.feet_world[hm::leg_index(now.front)], in.feet_world[hm::leg_index(now.hind)],
                      in.feet_world[hm::leg_index(next.front)], in.feet_world[hm::leg_index(next.hind)], in.com_world,
                      p_.align_max_shift_m, &clamped);
      if (clamped) ++counters_.align_clamped;
      y_m_from_ = y_m_to_;
      y_m_to_[hl::kMs] += shift;
      // and the trunk's heading back to the walk's: the next lift-off
      // then starts with neither pair's hips turned away from the line
      if (p_.hold_heading) y_m_to_[hl::kMyaw] = walk_heading_yaw(in);
      aligning_ = true;
      align_start_ = in.t_s;
    } else {
      pair_ = other(pair_);
      enter(WalkMode::LiftOff, in);
    }
  }
}

// The references of the current mode: the trunk's coordinates, the swing
// legs along their paths, the y_h preview.
void LineWalk::write_output(const WalkInput& in) {
  const double t = in.t_s - mode_start_;

  out_.kind = phase_kind(mode_);
  out_.pair = pair_;
  out_.balancing = true;
  out_.finished = mode_ == WalkMode::Done;
  out_.paper_mode = paper_mode(mode_, pair_);
  out_.ik_failed = false;
  // trunk coordinates: blends from y_m_from_ to y_m_to_ (LiftOff, MoveAlongLine, LineIntersection, the alignment)
  double s = 1.0, ds = 0.0, dds = 0.0, T = 1.0;
  if (mode_ == WalkMode::LiftOff) T = p_.lift_off_s;
  if (mode_ == WalkMode::MoveAlongLine) T = move_duration_;
  if (mode_ == WalkMode::LineIntersection) T = p_.intersection_s;
  if (mode_ == WalkMode::LiftOff || mode_ == WalkMode::MoveAlongLine || mode_ == WalkMode::LineIntersection)
    quintic(t / T, s, ds, dds);
  if (mode_ == WalkMode::TouchDown && aligning_) {
    T = p_.align_s;
    quintic((in.t_s - align_start_) / T, s, ds, dds);
  }
  const hl::MotionVector delta = y_m_to_ - y_m_from_;
  out_.y_m_ref = y_m_from_ + delta * s;
  out_.yd_m_ref = delta * (ds / T);
  out_.ydd_m_ff = delta * (dds / (T * T));
  // swing legs: along their paths (LiftOff, LineIntersection, TouchDown), else held
  const std::uint32_t ik_before = counters_.ik_failures;
  if (mode_ == WalkMode::LiftOff)
    swing_reference(in, t / p_.lift_off_s, p_.lift_off_s);
  else if (mode_ == WalkMode::LineIntersection)
    swing_reference(in, t / p_.intersection_s, p_.intersection_s);
  else if (mode_ == WalkMode::TouchDown || mode_ == WalkMode::FullStance || mode_ == WalkMode::Done)
    swing_reference(in, t / p_.touch_down_s, p_.touch_down_s);
  else {
    for (int j = 0; j < 2; ++j) {
      out_.y_m_ref.segment<3>(hl::kMswing + 3 * j) = swing_q_[j];
      out_.yd_m_ref.segment<3>(hl::kMswing + 3 * j).setZero();
      out_.ydd_m_ff.segment<3>(hl::kMswing + 3 * j).setZero();
    }
  }
  out_.ik_failed = counters_.ik_failures != ik_before;
  y_m_to_.segment<6>(hl::kMswing) = out_.y_m_ref.segment<6>(hl::kMswing);
  y_m_from_.segment<6>(hl::kMswing) = y_m_to_.segment<6>(hl::kMswing);
  // y_h: held at its value of the lift-off
  out_.preview.dt = preview_.preview_dt_s;
  out_.preview.count = preview_.preview_samples;
  // y_h: from its value at the lift-off to a level trunk's over the lift-off
  for (int i = 0; i < preview_.preview_samples; ++i) {
    double b, db, ddb;
    quintic((in.t_s - latch_t_ + i * preview_.preview_dt_s) / p_.lift_off_s, b, db, ddb);
    out_.preview.y_d[i] = y_lift_[hl::kYh] + (y_h_level_ - y_lift_[hl::kYh]) * b;
  }
  out_.y_h_ref = out_.preview.y_d[0];
}

}  // namespace hyq::motion_generator
