#pragma once
// Walking along a line while balancing (paper §IV, Fig. 3): the state machine
//   FullStance -> LiftOff14 -> MoveAlongLine23 -> LineIntersection14 ->
//   TouchDown14 -> LiftOff23 -> MoveAlongLine14 -> LineIntersection23 ->
//   TouchDown23 -> LiftOff14 ... -> FullStance
// ("14" = LF and RH, "23" = RF and LH). Each mode's reference is a motion of
// the balancer's coordinates y_m (hyq/support_line/types.hpp) that leaves the
// CoM on the support line, i.e. lies in the balance null space:
//  - LiftOff: the swing feet rise (and move out, to pass the stance feet of
//    their own end); then wait until balanced (|L|, |L_dot|, |d| small).
//  - MoveAlongLine: the trunk's coordinate s along the support line moves
//    forward (a quintic; the balancer's PD on y_m tracks it: the paper's PD on
//    the x-component of the stance feet, eq. 21), bringing the stance feet
//    from `foot_x_base + step/2` to `foot_x_base - step/2` in the base frame;
//    the swing feet ride with the trunk. Ends when s is reached.
//  - LineIntersection: the swing feet go to footholds `step/2` ahead of
//    their nominal x, at `clearance_m` above the stance feet's surface, with
//    the line through them passing under the CoM (x, y) as it will be with
//    the swing legs there: the front foothold on the walk's line, the hind
//    one moved across as needed.
//  - TouchDown: they go straight down; each foot stops where the estimator
//    reports its contact. Once both are, the trunk moves along the stance
//    line (s, over align_s) to where the new pair's line crosses it, so that
//    the next LiftOff hands the CoM over on the new line (not an addition of
//    the paper's: a CoM 4 mm off the new line made the new pair's hip swing
//    0.13 rad, as much as a 5 N push does); then the next LiftOff.
// Four feet in line are no support polygon (leg compliance makes even a few
// cm of foot spacing useless), so FullStance, at the start and at the end, is
// balanced on a pair with the other two feet held on the ground.
// The walk's line is the one of the feet at the start (their mean lateral
// position along the trunk's heading); the left feet touch down at
// +lateral_offset_m from it, the right feet at -lateral_offset_m.
// Plain library: no DDS, no clock (time is an input); step() does not allocate.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>

#include "hyq/model/hyq_model.hpp"
#include "hyq/motion_generator/motion_generator.hpp"
#include "hyq/support_line/chart.hpp"
#include "hyq/support_line/types.hpp"

namespace hyq::motion_generator {

enum class WalkMode : int {
  FullStance = 0,
  LiftOff,
  MoveAlongLine,
  LineIntersection,
  TouchDown,
  Done,  ///< the final full stance
};
const char* to_string(WalkMode m);

struct LineWalkParams {
  double distance_m = 1.0;                             ///< the trunk's travel along the line (user-given)
  double step_m = 0.2;                                 ///< trunk travel of one MoveAlongLine
  hl::StancePair first_pair = hl::StancePair::RF_LH;   ///< first stance pair (RF_LH: LiftOff14 first)
  std::array<double, 2> foot_x_base{0.3435, -0.3435};  ///< nominal foot x in the base frame: front, hind [m]
  double lateral_offset_m = 0.015;                     ///< left feet at +, right feet at - this from the line
  double max_lateral_correction_m =
      0.01;  ///< limit of the hind foothold's shift that puts the swing line under the CoM
  double max_foothold_offset_m =
      1.0;  ///< and of its distance from the walk's line (the bridge's half width less the landing error)
  /// A swing foot lands at least this far (along the walk) ahead of the other
  /// foot of its end: the two feet of one end, 2 lateral_offset_m apart,
  /// would overlap side by side (the walk's last, shorter step put them so).
  double min_stagger_m = 0.06;
  double full_stance_s = 0.05;  ///< the initial full stance
  double lift_off_s = 0.6;
  double lift_m = 0.06;    ///< swing feet rise (above their foothold)
  double spread_m = 0.10;  ///< and move outwards, away from the line
  /// hold_heading: the trunk heads along the walk (else each lift-off keeps
  /// the yaw it has, which drifts), turned by stance_yaw_rad towards the
  /// stance pair (RF_LH: +, to the left) during each MoveAlongLine and back
  /// to the walk's heading for the line intersection and the touch-down.
  bool hold_heading = false;
  double stance_yaw_rad = 0.0;
  /// The lift-off's spread starts only once the foot is out of contact and
  /// 1 cm up (else the path goes up and out at once).
  bool spread_when_clear = false;
  double move_s = 1.5;  ///< MoveAlongLine, for a full step (shorter steps: proportionally, at least half)
  double intersection_s = 0.8;
  double clearance_m = 0.02;  ///< LineIntersection ends this far above the foothold
  /// LineIntersection: the swing feet come in across the walk over the path's
  /// last part (s^3), not along a straight line (the foot passes the other
  /// foot of its end further out)
  bool pass_wide = true;
  double touch_down_s = 0.5;  ///< descent to depth_m below the foothold
  double touch_down_depth_m = 0.03;
  double touch_down_timeout_s = 1.0;  ///< after the descent: go on without contact (counted)
  /// A foot that has made contact is held this far below where it stands,
  /// so that it keeps some load (< 0: at its descent's path point when the
  /// contact was seen, which lies as far below the ground as the press had
  /// grown by then: ~2 cm with the estimator's 80 N contact threshold, and
  /// the balanced pair's law reads the landed feet's support as a push)
  double touch_down_hold_depth_m = 0.005;
  double hold_depth_m = 0.01;  ///< FullStance: the unbalanced pair's feet pressed this far down
  // after a touch-down, before the next lift-off: the trunk moves along the
  // stance line to where it crosses the new one, so that the next pair takes
  // the CoM on its line (a CoM a few mm off it costs the new pair's hip a
  // swing the size of a push's); 0 s = off
  double align_s = 0.4;
  double align_max_shift_m = 0.05;
  // "balanced" (end of LiftOff): all below, for balanced_hold_s
  double balanced_max_L = 1.0;      ///< N m s
  double balanced_max_Ld = 6.0;     ///< N m
  double balanced_max_d_m = 0.006;  ///< CoM distance to the line
  double balanced_hold_s = 0.1;
  double balanced_timeout_s = 4.0;  ///< then go on anyway (counted)
  // "position reached" (end of MoveAlongLine)
  double position_tolerance_m = 0.01;
  double position_timeout_s = 1.0;            ///< after the trajectory; then go on (counted)
  bool balanced_before_intersection = false;  ///< MoveAlongLine also waits for "balanced" (at most balanced_timeout_s)
  bool balanced_before_lift_off = false;      ///< the alignment on four feet too, before the pair changes
  // those two waits' "balanced" may be stricter (settled.*); by default the
  // lift-off's (stricter ones, 0.3 / 3.0, made the walk fail more under pushes)
  double settled_max_L = 1.0;   ///< N m s
  double settled_max_Ld = 6.0;  ///< N m
  /// and the balancer's estimate of the external moment about the line
  /// below this (0 = not checked): a push carried by the hip (balancer
  /// external_moment.hip_share) leaves |L|, |L_dot| and d small but holds
  /// the hip towards one side's stops; the walk then waits for its end
  double settled_max_external_moment = 0.0;  ///< N m
};

/// Inputs of one step: those of the scripted phases (robot time, the
/// estimated posture and feet), the estimated contacts and CoM, and the
/// balancer's virtual-pendulum feedback of the same stamp.
struct WalkInput : MotionInput {
  std::array<bool, 4> contact{};                                    ///< estimated contacts
  Eigen::Vector3d base_linear_velocity = Eigen::Vector3d::Zero();   ///< estimated, world frame
  Eigen::Vector3d base_angular_velocity = Eigen::Vector3d::Zero();  ///< estimated, base frame
  Eigen::Vector3d com_world = Eigen::Vector3d::Zero();
  bool balancing = false;  ///< the balancer balances (not refused) on the commanded pair
  double L = 0.0, L_dot = 0.0, com_line_distance = 0.0;
  double external_moment = 0.0;  ///< the balancer's estimate about the line, N m
};

struct WalkCounters {
  std::uint32_t steps = 0;          ///< touch-downs completed
  std::uint32_t align_clamped = 0;  ///< alignments cut to align_max_shift_m (or lines too parallel)
  std::uint32_t balanced_timeouts = 0;
  std::uint32_t position_timeouts = 0;
  std::uint32_t touch_down_timeouts = 0;
  std::uint32_t ik_failures = 0;
};

/// The shift along the stance line (front - hind, horizontal) that puts the
/// CoM, projected onto that line, on the line through the new pair's feet:
/// where the two lines cross. Clamped to +-max_shift; `clamped` tells when
/// the cut (or lines within ~1 degree of parallel, where no shift helps) left
/// the CoM off the new line.
double align_shift(const Eigen::Vector3d& stance_front, const Eigen::Vector3d& stance_hind,
                   const Eigen::Vector3d& new_front, const Eigen::Vector3d& new_hind, const Eigen::Vector3d& com,
                   double max_shift, bool* clamped = nullptr);

class LineWalk {
 public:
  /// Throws std::invalid_argument for inconsistent parameters.
  LineWalk(const hm::Model& model, const LineWalkParams& params, const MotionParams& preview);
  const MotionOutput& step(const WalkInput& in);
  WalkMode mode() const { return mode_; }
  hl::StancePair pair() const { return pair_; }
  double travelled_m() const { return travelled_; }
  const WalkCounters& counters() const { return counters_; }
  /// Foothold targets of the current swing feet (world), set on entry to LineIntersection.
  const std::array<Eigen::Vector3d, 2>& footholds() const { return foothold_; }

 private:
  void events(const WalkInput& in, double dt, double t);
  void move_along_line_events(const WalkInput& in, double dt, double t);
  void touch_down_events(const WalkInput& in, double dt, double t);
  void write_output(const WalkInput& in);
  struct SwingPath {  // foot path of one swing leg: quintic from p0 to p1
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
    /// the part of p1 - p0 that waits until the foot is off the ground (the lift-off's spread)
    Eigen::Vector3d late = Eigen::Vector3d::Zero();
    double late_g = 1.0;  ///< its progress in [0, 1]
    /// the part of p1 - p0 across the walk that follows s^3 instead of s (the
    /// line intersection's move in: the foot stays out while it passes the
    /// other foot of its end)
    Eigen::Vector3d across = Eigen::Vector3d::Zero();
    double late_t0 = -1.0;  ///< when it started (robot time); < 0: not yet
    int free_steps = 0;     ///< samples in a row without contact
    double start_z = 0.0;   ///< world height of the foot when the path began (estimated)
    bool world = false;     ///< p0, p1 in the world frame (else the base frame)
    bool frozen = false;    ///< on the ground: held at p_world
    Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  };
  void enter(WalkMode m, const WalkInput& in);
  // latches y_m of the measured posture; swing feet paths: up by lift_m, out by spread_m
  /// turn: the trunk's heading goes to the walk's (+ stance_yaw_rad), else it is held.
  void latch(const WalkInput& in, double lift_m, double spread_m, bool turn);
  /// Chart coordinates (about `line`, the current pair) of the trunk where it is, level, heading world_yaw.
  hl::VirtualVector level_chart(const WalkInput& in, const hl::SupportLine& line, double world_yaw) const;
  /// Chart yaw (about the current pair's line) of the walk's own heading.
  double walk_heading_yaw(const WalkInput& in) const;
  void plan_footholds(const WalkInput& in);
  void swing_reference(const WalkInput& in, double tau, double duration);
  bool spread_done() const;  ///< the lift-off's spread is complete
  /// Swing foot j held in the world at p_base (the measured pose), pressed depth_m below it.
  void hold(int j, const WalkInput& in, const Eigen::Vector3d& p_base, double depth_m = 0.0);
  /// Base-frame point at s in [0, 1] of a path (world paths through the measured pose).
  Eigen::Vector3d path_point(const SwingPath& path, const WalkInput& in, double s) const;
  /// "balanced" (settled: with the stricter settled_max_* thresholds), held for balanced_hold_s
  bool balanced(const WalkInput& in, double dt, bool settled = false);
  Eigen::Vector3d to_walk_frame(const Eigen::Vector3d& p_world) const;

  const hm::Model& model_;
  hm::Data data_;  ///< preallocated (CoM of the planned posture)
  LineWalkParams p_;
  MotionParams preview_;
  WalkMode mode_ = WalkMode::FullStance;
  hl::StancePair pair_;
  bool started_ = false;
  double mode_start_ = 0.0, last_t_ = 0.0, balanced_for_ = 0.0;
  double travelled_ = 0.0, move_ = 0.0, move_duration_ = 0.0;
  int contact_steps_[2] = {0, 0};
  bool aligning_ = false;  ///< TouchDown: both feet down, the trunk moving to the lines' crossing
  double align_start_ = 0.0;
  // the walk frame: origin on the line, x along the heading (horizontal)
  Eigen::Vector3d walk_origin_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d walk_R_ = Eigen::Matrix3d::Identity();  ///< walk -> world
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();       ///< the trunk's orientation of this step (base -> world)
  double surface_z_ = 0.0;                                ///< foot-centre height of the stance feet
  hl::VirtualVector y_lift_ = hl::VirtualVector::Zero();  ///< latched at lift-off
  bool y_lift_valid_ = false;
  double l_nominal_ = 0.0, pitch_nominal_ = 0.0;  ///< of the first lift-off
  double y_h_level_ = 0.0;                        ///< y_h of a level trunk, at the latch
  double y_yaw_target_ = 0.0;                     ///< chart yaw of the heading latched
  bool turn_pending_ = false;                     ///< the latched heading is set at the MoveAlongLine
  bool reached_ = false;                          ///< MoveAlongLine: the position was reached
  double latch_t_ = 0.0;
  std::array<Eigen::Vector3d, 2> swing_q_{};  ///< swing legs' joint references
  hl::MotionVector y_m_from_ = hl::MotionVector::Zero(), y_m_to_ = hl::MotionVector::Zero();
  std::array<SwingPath, 2> swing_{};
  std::array<Eigen::Vector3d, 2> foothold_{};
  WalkCounters counters_;
  MotionOutput out_;
};

}  // namespace hyq::motion_generator
