// The Ninja walk's state machine (hyq/motion_generator/line_walk.hpp) driving
// an ideal robot: the posture is q(y) (eq. 21) of the references, i.e. the
// balancer tracks y_m exactly and the pendulum coordinates stay where they
// were; stance feet stay put, a swing foot is in contact once it reaches the
// surface. Checks the order of the modes (paper Fig. 3), the distance, the
// footholds on the line, the swing feet's clearance, the events' timeouts and
// bad parameters.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "hyq/motion_generator/line_walk.hpp"
#include "hyq/support_line/chart.hpp"
#include "mg_test_util.hpp"

namespace {

constexpr double kSurface = 0.62175;  // foot-centre height on a top at 0.6 m

// The scenario's start: four feet in line, RF and LH 0.2 m ahead of LF and RH.
struct IdealRobot {
  hm::ConfigVector q;
  std::array<Eigen::Vector3d, 4> feet{};
  std::array<bool, 4> contact{true, true, true, true};
  hm::IkStatus last_ik = hm::IkStatus::Ok;

  IdealRobot() {
    hm::JointVector j;
    j << 0.3309, 0.9152, -1.3624, 0.3208, 0.5659, -1.4225, 0.3309, -0.9152, 1.3624, 0.3208, -0.5659, 1.4225;
    q = hm::make_configuration(Eigen::Vector3d(-0.4735, 0.0032, 1.19), Eigen::Quaterniond::Identity(), j);
    update_feet();
  }
  void update_feet() {
    hm::Data d(model());
    hm::forward_kinematics(model(), d, q);
    hm::update_frame_placements(model(), d);
    feet = d.foot_pos_world;
  }
  mg::WalkInput input(double t) const {
    mg::WalkInput in;
    in.t_s = t;
    in.q = q;
    in.feet_world = feet;
    in.contact = contact;
    hm::Data d(model());
    hm::compute_center_of_mass(model(), d, q);
    in.com_world = d.com;
    in.balancing = true;
    return in;
  }
  // q(y) of the references: the pendulum coordinates as they are, y_m as commanded
  void follow(const mg::MotionOutput& out) {
    const hl::StanceLegs legs = hl::stance_legs(out.pair);
    const auto line = hl::make_support_line(feet[hm::leg_index(legs.front)], feet[hm::leg_index(legs.hind)]);
    hl::VirtualVector y = hl::virtual_coordinates(line, out.pair, q);
    y.tail<hl::kNumMotion>() = out.y_m_ref;
    hm::ConfigVector q_new;
    last_ik = hl::configuration_from_virtual(model(), line, out.pair, y, hm::joint_positions(q), q_new);
    if (last_ik == hm::IkStatus::Ok) q = q_new;
    const std::array<Eigen::Vector3d, 4> before = feet;
    update_feet();
    for (int f = 0; f < 4; ++f) {
      const hm::Leg leg = static_cast<hm::Leg>(f);
      const bool stance = leg == legs.front || leg == legs.hind;
      if (stance) feet[f] = before[f];  // numerically: they do not move
      contact[f] = stance || feet[f].z() <= kSurface + 1e-4;
    }
  }
};

mg::LineWalkParams walk_params(double distance) {
  mg::LineWalkParams p;
  p.distance_m = distance;
  p.step_m = 0.2;
  return p;
}

struct WalkRun {
  std::vector<int> modes;  // paper modes, each change
  std::vector<std::array<Eigen::Vector3d, 2>> footholds;
  double min_swing_height_above_surface = 1e9;  // outside TouchDown and FullStance
  double t_end = 0;
  int ik_failures = 0;
  mg::WalkMode final_mode = mg::WalkMode::FullStance;
  mg::WalkCounters counters;
  double travelled = 0;
  Eigen::Vector3d base_start, base_end;
  std::array<Eigen::Vector3d, 4> feet_end{};
  // at the start of each LineIntersection: the stance pair and the trunk's heading (world yaw)
  std::vector<std::pair<hl::StancePair, double>> headings;
  std::vector<double> headings_touch_down;       // at the start of each TouchDown
  double max_stance_haa_at_intersection = -1e9;  // stance HAA at the start of each LineIntersection
  // during a LineIntersection, a swing foot within 8 cm (along x) of the
  // stance foot of its end and less than 8 cm above it: their smallest
  // lateral distance
  double min_pass_gap = 1e9;
  // the smallest x distance of the two feet of one end, all four down
  double min_stagger_down = 1e9;
};

WalkRun walk(const mg::LineWalkParams& params, double max_t = 80.0, bool balanced = true, bool contacts = true) {
  IdealRobot robot;
  mg::LineWalk w(model(), params, {});
  WalkRun r;
  r.base_start = robot.q.head<3>();
  mg::WalkMode last_mode = mg::WalkMode::FullStance;
  for (double t = 0; t < max_t; t += 0.004) {
    mg::WalkInput in = robot.input(t);
    in.balancing = balanced;
    if (!contacts)
      for (int f = 0; f < 4; ++f) in.contact[f] = false;
    const mg::MotionOutput& out = w.step(in);
    const int mode = static_cast<int>(out.paper_mode);
    if (r.modes.empty() || r.modes.back() != mode) r.modes.push_back(mode);
    if (w.mode() == mg::WalkMode::LineIntersection && last_mode != mg::WalkMode::LineIntersection) {
      r.footholds.push_back(w.footholds());
      const Eigen::Matrix3d R = hm::base_quaternion(robot.q).normalized().toRotationMatrix();
      r.headings.emplace_back(w.pair(), std::atan2(R(1, 0), R(0, 0)));
      const hl::StanceLegs legs = hl::stance_legs(w.pair());
      for (const hm::Leg leg : {legs.front, legs.hind})
        r.max_stance_haa_at_intersection =
            std::max(r.max_stance_haa_at_intersection, hm::joint_positions(robot.q)[3 * hm::leg_index(leg)]);
    }
    if (w.mode() == mg::WalkMode::TouchDown && last_mode != mg::WalkMode::TouchDown) {
      const Eigen::Matrix3d R = hm::base_quaternion(robot.q).normalized().toRotationMatrix();
      r.headings_touch_down.push_back(std::atan2(R(1, 0), R(0, 0)));
    }
    last_mode = w.mode();
    robot.follow(out);
    if (robot.last_ik != hm::IkStatus::Ok) ++r.ik_failures;
    if (w.mode() == mg::WalkMode::LineIntersection || w.mode() == mg::WalkMode::MoveAlongLine) {
      // the surface: where the stance feet stand
      const hl::StanceLegs legs = hl::stance_legs(w.pair());
      const double surface =
          0.5 * (robot.feet[hm::leg_index(legs.front)].z() + robot.feet[hm::leg_index(legs.hind)].z());
      for (const hm::Leg leg : legs.swing)
        r.min_swing_height_above_surface =
            std::min(r.min_swing_height_above_surface, robot.feet[hm::leg_index(leg)].z() - surface);
    }
    if (w.mode() == mg::WalkMode::LineIntersection) {
      const hl::StanceLegs legs = hl::stance_legs(w.pair());
      for (const hm::Leg leg : legs.swing) {
        const bool front = leg == hm::Leg::LF || leg == hm::Leg::RF;
        const Eigen::Vector3d d =
            robot.feet[hm::leg_index(leg)] - robot.feet[hm::leg_index(front ? legs.front : legs.hind)];
        if (std::abs(d.x()) < 0.08 && d.z() < 0.08) r.min_pass_gap = std::min(r.min_pass_gap, std::abs(d.y()));
      }
    }
    if (robot.contact[0] && robot.contact[1] && robot.contact[2] && robot.contact[3] && t > 0.5) {
      r.min_stagger_down = std::min(r.min_stagger_down, std::abs(robot.feet[0].x() - robot.feet[1].x()));
      r.min_stagger_down = std::min(r.min_stagger_down, std::abs(robot.feet[2].x() - robot.feet[3].x()));
    }
    r.t_end = t;
    if (w.mode() == mg::WalkMode::Done && t > 1.0) break;
  }
  r.final_mode = w.mode();
  r.counters = w.counters();
  r.travelled = w.travelled_m();
  r.base_end = robot.q.head<3>();
  r.feet_end = robot.feet;
  return r;
}

TEST(LineWalk, ModesFollowThePapersStateMachine) {
  const WalkRun r = walk(walk_params(0.8));
  ASSERT_EQ(r.final_mode, mg::WalkMode::Done);
  // FullStance, then LO14 MAL23 LI14 TD14 LO23 MAL14 LI23 TD23 ..., then FullStance
  ASSERT_GE(r.modes.size(), 10u);
  EXPECT_EQ(r.modes.front(), 0);
  EXPECT_EQ(r.modes.back(), 0);
  for (std::size_t i = 1; i + 1 < r.modes.size(); ++i) {
    const int expected = (static_cast<int>(i) - 1) % 8 + 1;
    EXPECT_EQ(r.modes[i], expected) << "mode change " << i;
  }
  // 0.8 m in steps of 0.2 m: four MoveAlongLine, four touch-downs
  EXPECT_EQ(r.modes.size(), 2u + 4u * 4u);
  EXPECT_EQ(r.counters.steps, 4u);
  EXPECT_EQ(r.counters.balanced_timeouts + r.counters.position_timeouts + r.counters.touch_down_timeouts, 0u);
  EXPECT_EQ(r.ik_failures, 0);
  EXPECT_EQ(r.counters.ik_failures, 0u);
}

TEST(LineWalk, TheTrunkTravelsTheDistanceAlongTheLine) {
  const mg::LineWalkParams p = walk_params(1.0);
  const WalkRun r = walk(p);
  ASSERT_EQ(r.final_mode, mg::WalkMode::Done);
  EXPECT_NEAR(r.travelled, 1.0, 1e-9);
  EXPECT_NEAR(r.base_end.x() - r.base_start.x(), 1.0, 0.02);
  // (the ideal robot does not balance: its CoM leaves the stance line as the
  // swing legs move, and the alignments along the slanted stance lines move
  // the trunk sideways by a few mm per step)
  EXPECT_NEAR(r.base_end.y(), 0.0, 0.015);
  // the feet moved forward by the distance on average, each within a step
  // of it (five steps: the last pair put down ends a step ahead), and the
  // stagger that keeps the feet of one end from landing side by side
  const IdealRobot start;
  double mean = 0;
  for (int f = 0; f < 4; ++f) {
    const double dx = r.feet_end[f].x() - start.feet[f].x();
    EXPECT_NEAR(dx, 1.0, p.step_m + p.min_stagger_m + 0.01) << "foot " << f;
    mean += dx / 4;
  }
  EXPECT_NEAR(mean, 1.0, 0.01);
}

// A landed foot is held touch_down_hold_depth_m below where it stood when
// its contact was seen (the ideal robot tracks that exactly, having no
// ground), not at its descent's path point, which lies deeper the later the
// contact is seen.
TEST(LineWalk, ALandedFootIsHeldItsHoldDepthBelowWhereItTouched) {
  mg::LineWalkParams shallow = walk_params(0.4), deeper = shallow, at_path = shallow;
  shallow.touch_down_hold_depth_m = 0.0;
  deeper.touch_down_hold_depth_m = 0.004;
  at_path.touch_down_hold_depth_m = -1.0;
  const WalkRun a = walk(shallow), b = walk(deeper), c = walk(at_path);
  ASSERT_EQ(a.final_mode, mg::WalkMode::Done);
  for (int f = 0; f < 4; ++f) {
    EXPECT_NEAR(a.feet_end[f].z() - b.feet_end[f].z(), 0.004, 5e-4) << "foot " << f;
    // at the path point: deeper than at zero depth (the descent went on until the contact was seen)
    EXPECT_LT(c.feet_end[f].z(), a.feet_end[f].z() - 2e-4) << "foot " << f;
  }
}

TEST(LineWalk, FootholdsLieOnTheLineAndUnderTheCom) {
  const mg::LineWalkParams p = walk_params(1.0);
  const WalkRun r = walk(p);
  ASSERT_EQ(r.footholds.size(), 5u);
  for (const auto& pair : r.footholds) {
    for (const auto& f : pair) {
      EXPECT_LE(std::abs(f.y()), p.lateral_offset_m + p.max_lateral_correction_m + 1e-9);
      // the ideal robot has no ground: its feet sink a little at each
      // contact, and then by the hold depth
      EXPECT_NEAR(f.z(), kSurface, p.touch_down_hold_depth_m + 3e-3);
    }
    // a left and a right foot: opposite sides of the line, front one ahead
    EXPECT_LT(pair[0].y() * pair[1].y(), 0.0);
  }
  // the feet ended where the footholds were (the ideal robot tracks exactly)
  for (int f = 0; f < 4; ++f) EXPECT_LE(std::abs(r.feet_end[f].y()), 0.03);
}

TEST(LineWalk, FootholdsStayWithinTheirLargestOffset) {
  mg::LineWalkParams p = walk_params(1.0);
  p.max_foothold_offset_m = p.lateral_offset_m;  // no room for the hind foot's correction
  const WalkRun r = walk(p);
  ASSERT_EQ(r.footholds.size(), 5u);
  for (const auto& pair : r.footholds)
    for (const auto& f : pair)
      EXPECT_LE(std::abs(f.y()), p.lateral_offset_m + 1e-5);  // the walk's origin: the feet's mean
  EXPECT_EQ(r.final_mode, mg::WalkMode::Done);
}

// During each MoveAlongLine the trunk turns by stance_yaw_rad towards the
// stance pair (RF_LH: +), which takes the stance HAA joints away from their
// adduction stop; back to the walk's heading for the touch-down.
TEST(LineWalk, TheTrunkTurnsTowardsEachStancePair) {
  mg::LineWalkParams straight = walk_params(0.6);
  straight.hold_heading = true;
  mg::LineWalkParams turned = straight;
  turned.stance_yaw_rad = 0.05;
  const WalkRun r0 = walk(straight), r1 = walk(turned);
  ASSERT_EQ(r1.final_mode, mg::WalkMode::Done);
  ASSERT_EQ(r1.headings.size(), 3u);
  for (const auto& [pair, yaw] : r0.headings) EXPECT_NEAR(yaw, 0.0, 2e-3);
  for (const auto& [pair, yaw] : r1.headings)
    EXPECT_NEAR(yaw, (pair == hl::StancePair::RF_LH ? 1.0 : -1.0) * turned.stance_yaw_rad, 2e-3);
  // back to the walk's heading for the touch-down
  ASSERT_EQ(r1.headings_touch_down.size(), 3u);
  for (const double yaw : r1.headings_touch_down) EXPECT_NEAR(yaw, 0.0, 2e-3);
  // the hips 0.3735 m x 0.05 rad closer to the line, ~0.57 m above it: the
  // largest stance HAA at the end of the move comes down by ~0.02 (the
  // trunk's sideways motion along the slanted line takes some of the 0.03)
  EXPECT_LT(r1.max_stance_haa_at_intersection, r0.max_stance_haa_at_intersection - 0.015);
  EXPECT_EQ(r1.ik_failures, 0);
}

// A swing foot rises before it spreads: one that moves out while it still
// carries load slides over the bridge's edge.
TEST(LineWalk, LiftOffRaisesTheFeetBeforeSpreadingThem) {
  for (const double yaw : {0.0, 0.05}) {  // the heading's turn must not drag them either
    SCOPED_TRACE(yaw);
    mg::LineWalkParams p = walk_params(0.2);
    p.hold_heading = true;
    p.stance_yaw_rad = yaw;
    p.spread_when_clear = true;
    IdealRobot robot;
    mg::LineWalk w(model(), p, {});
    std::array<Eigen::Vector3d, 2> start{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    bool lifting = false, checked = false;
    double spread_end = 0;
    for (double t = 0; t < 5 && !checked; t += 0.004) {
      robot.follow(w.step(robot.input(t)));
      const hl::StanceLegs legs = hl::stance_legs(w.pair());
      if (w.mode() == mg::WalkMode::LiftOff && !lifting) {
        lifting = true;
        for (int j = 0; j < 2; ++j) start[j] = robot.feet[hm::leg_index(legs.swing[j])];
      }
      if (!lifting) continue;
      for (int j = 0; j < 2; ++j) {
        const Eigen::Vector3d d = robot.feet[hm::leg_index(legs.swing[j])] - start[j];
        if (d.z() < 0.01) {
          EXPECT_LT(std::abs(d.y()), 0.002) << "t " << t;  // not out before it is 1 cm up
        }
        spread_end = std::max(spread_end, std::abs(d.y()));
      }
      if (w.mode() != mg::WalkMode::LiftOff) checked = true;
    }
    ASSERT_TRUE(checked);
    EXPECT_NEAR(spread_end, p.spread_m, 0.005);
  }
}

// The two feet of one end, 3 cm apart across the line, must not land side by
// side (their 4.35 cm spheres would overlap): the walk's last, shorter step
// put them so.
TEST(LineWalk, TheFeetOfOneEndNeverStandSideBySide) {
  double least_without = 1e9;
  // a last step of a quarter step or a little more: 4-5 cm apart without
  for (const double distance : {0.44, 0.645, 0.85}) {
    SCOPED_TRACE(distance);
    mg::LineWalkParams p = walk_params(distance);
    p.min_stagger_m = 0.0;
    const WalkRun r0 = walk(p);
    least_without = std::min(least_without, r0.min_stagger_down);
    p.min_stagger_m = 0.08;
    const WalkRun r = walk(p);
    ASSERT_EQ(r.final_mode, mg::WalkMode::Done);
    EXPECT_GE(r.min_stagger_down, p.min_stagger_m - 0.005);
    EXPECT_EQ(r.ik_failures, 0);
  }
  EXPECT_LT(least_without, 0.05);  // the case exists
}

// pass_wide: a swing foot comes in across the line over the end of its path,
// so it passes the stance foot of its end further out; it lands where it
// would have.
TEST(LineWalk, PassWideKeepsASwingFootOutWhilePassingTheOtherFootOfItsEnd) {
  mg::LineWalkParams p = walk_params(0.6);
  p.pass_wide = false;
  const WalkRun straight = walk(p);
  p.pass_wide = true;
  const WalkRun wide = walk(p);
  ASSERT_EQ(wide.final_mode, mg::WalkMode::Done);
  EXPECT_GT(wide.min_pass_gap, straight.min_pass_gap + 0.01);
  ASSERT_EQ(wide.footholds.size(), straight.footholds.size());
  for (int f = 0; f < 4; ++f) EXPECT_LT((wide.feet_end[f] - straight.feet_end[f]).norm(), 2e-3) << "foot " << f;
  EXPECT_GE(wide.min_swing_height_above_surface, p.clearance_m - 1e-3);
  EXPECT_EQ(wide.ik_failures, 0);
}

TEST(LineWalk, SwingFeetStayAboveTheSurfaceUntilTouchDown) {
  const mg::LineWalkParams p = walk_params(0.6);
  const WalkRun r = walk(p);
  ASSERT_EQ(r.final_mode, mg::WalkMode::Done);
  EXPECT_GE(r.min_swing_height_above_surface, p.clearance_m - 1e-3);
}

TEST(LineWalk, WaitsForBalanceAndCountsTheTimeout) {
  mg::LineWalkParams p = walk_params(0.2);
  p.balanced_timeout_s = 2.0;
  // balanced: the first MoveAlongLine starts right after the lift-off
  IdealRobot robot;
  mg::LineWalk w(model(), p, {});
  double t_move_balanced = -1, t_move_unbalanced = -1;
  for (double t = 0; t < 10 && t_move_balanced < 0; t += 0.004) {
    const auto& out = w.step(robot.input(t));
    robot.follow(out);
    if (w.mode() == mg::WalkMode::MoveAlongLine) t_move_balanced = t;
  }
  IdealRobot robot2;
  mg::LineWalk w2(model(), p, {});
  for (double t = 0; t < 10 && t_move_unbalanced < 0; t += 0.004) {
    mg::WalkInput in = robot2.input(t);
    in.L = 5.0;  // not balanced
    robot2.follow(w2.step(in));
    if (w2.mode() == mg::WalkMode::MoveAlongLine) t_move_unbalanced = t;
  }
  ASSERT_GT(t_move_balanced, 0);
  ASSERT_GT(t_move_unbalanced, 0);
  EXPECT_NEAR(t_move_balanced, p.full_stance_s + p.lift_off_s + p.balanced_hold_s, 0.02);
  EXPECT_NEAR(t_move_unbalanced, p.full_stance_s + p.lift_off_s + p.balanced_timeout_s, 0.02);
  EXPECT_EQ(w.counters().balanced_timeouts, 0u);
  EXPECT_EQ(w2.counters().balanced_timeouts, 1u);
}

// Drives the ideal robot; from the first step in mode `from` on, the input
// says "not balanced" (|L| = 5), or with `pushed_moment` != 0 says balanced
// but pushed (the balancer's external-moment estimate at that value).
// Returns when the walk enters mode `until` for the n-th time.
struct UnbalancedRun {
  double t_from = -1, t_until = -1;
};
UnbalancedRun run_unbalanced_from(mg::LineWalk& w, mg::WalkMode from, mg::WalkMode until, int n, double max_t,
                                  double pushed_moment = 0.0) {
  IdealRobot robot;
  UnbalancedRun r;
  int entries = 0;
  mg::WalkMode last = mg::WalkMode::FullStance;
  for (double t = 0; t < max_t && r.t_until < 0; t += 0.004) {
    mg::WalkInput in = robot.input(t);
    if (r.t_from >= 0) {
      if (pushed_moment != 0.0)
        in.external_moment = pushed_moment;
      else
        in.L = 5.0;
    }
    robot.follow(w.step(in));
    if (w.mode() == from && r.t_from < 0) r.t_from = t;
    if (w.mode() == until && last != until && ++entries == n) r.t_until = t;
    last = w.mode();
  }
  return r;
}

TEST(LineWalk, TheLineIntersectionCanWaitForBalance) {
  mg::LineWalkParams p = walk_params(0.2);
  p.balanced_timeout_s = 2.0;
  p.balanced_before_intersection = true;
  // unbalanced from the end of the lift-off's wait on: the MoveAlongLine
  // waits balanced_timeout_s after its trajectory, counted
  mg::LineWalk w(model(), p, {});
  const UnbalancedRun u = run_unbalanced_from(w, mg::WalkMode::MoveAlongLine, mg::WalkMode::LineIntersection, 1, 12.0);
  const double t_move = u.t_from, t_intersection = u.t_until;
  ASSERT_GT(t_move, 0);
  ASSERT_GT(t_intersection, 0);
  EXPECT_NEAR(t_intersection - t_move, p.move_s + p.balanced_timeout_s, 0.02);
  EXPECT_EQ(w.counters().balanced_timeouts, 1u);
  // balanced: right after the trajectory (and balanced_hold_s)
  const WalkRun r = walk(p);
  EXPECT_EQ(r.counters.balanced_timeouts, 0u);
  EXPECT_EQ(r.final_mode, mg::WalkMode::Done);
}

// A push the hip carries leaves L, L_dot and d small: the wait before the
// line intersection asks the balancer's external-moment estimate too, when
// settled_max_external_moment is set, and only then.
TEST(LineWalk, TheLineIntersectionCanWaitForAPushToEnd) {
  mg::LineWalkParams p = walk_params(0.2);
  p.balanced_timeout_s = 2.0;
  p.balanced_before_intersection = true;
  p.settled_max_external_moment = 1.5;
  auto wait = [&](const mg::LineWalkParams& params, double moment, std::uint32_t& timeouts) {
    mg::LineWalk w(model(), params, {});
    const UnbalancedRun u =
        run_unbalanced_from(w, mg::WalkMode::MoveAlongLine, mg::WalkMode::LineIntersection, 1, 12.0, moment);
    timeouts = w.counters().balanced_timeouts;
    return u.t_from > 0 && u.t_until > 0 ? u.t_until - u.t_from : -1.0;
  };
  std::uint32_t timeouts = 0;
  // pushed (3 N m, either way): the timeout, counted
  EXPECT_NEAR(wait(p, 3.0, timeouts), p.move_s + p.balanced_timeout_s, 0.02);
  EXPECT_EQ(timeouts, 1u);
  EXPECT_NEAR(wait(p, -3.0, timeouts), p.move_s + p.balanced_timeout_s, 0.02);
  // below the threshold, or not checked: right after the trajectory
  EXPECT_NEAR(wait(p, 1.0, timeouts), p.move_s + p.balanced_hold_s, 0.02);
  EXPECT_EQ(timeouts, 0u);
  mg::LineWalkParams unchecked = p;
  unchecked.settled_max_external_moment = 0.0;
  EXPECT_NEAR(wait(unchecked, 3.0, timeouts), p.move_s + p.balanced_hold_s, 0.02);
  EXPECT_EQ(timeouts, 0u);
}

TEST(LineWalk, TheChangeOfPairCanWaitForBalance) {
  mg::LineWalkParams p = walk_params(0.6);
  p.balanced_timeout_s = 1.5;
  p.balanced_before_lift_off = true;
  // unbalanced once the first touch-down has its feet down: the second
  // lift-off waits balanced_timeout_s after the alignment, counted
  mg::LineWalk w(model(), p, {});
  const UnbalancedRun u = run_unbalanced_from(w, mg::WalkMode::TouchDown, mg::WalkMode::LiftOff, 2, 20.0);
  const double t_td = u.t_from, t_lift2 = u.t_until;
  ASSERT_GT(t_lift2, 0);
  // the descent (contact before its end), then the alignment and the wait
  EXPECT_GT(t_lift2 - t_td, p.align_s + p.balanced_timeout_s);
  EXPECT_LT(t_lift2 - t_td, p.touch_down_s + p.align_s + p.balanced_timeout_s + 0.02);
  EXPECT_EQ(w.counters().balanced_timeouts, 1u);
  const WalkRun r = walk(p);
  EXPECT_EQ(r.counters.balanced_timeouts, 0u);
  EXPECT_EQ(r.final_mode, mg::WalkMode::Done);
}

// Two in-line diagonals 3 cm apart at the ends: the CoM, moved along the
// stance line by the shift, lands on the new line.
TEST(AlignShift, PutsTheComOnTheLinesCrossing) {
  const Eigen::Vector3d rf(0.35, -0.015, 0.6), lh(-0.35, 0.015, 0.6);  // stance RF-LH
  const Eigen::Vector3d lf(0.55, 0.015, 0.6), rh(-0.15, -0.02, 0.6);   // the new pair LF-RH
  const Eigen::Vector3d a = Eigen::Vector3d(rf - lh).normalized();
  for (const double along : {-0.03, 0.0, 0.04}) {
    const Eigen::Vector3d com = lh + a * (0.35 + along) + Eigen::Vector3d(0, 0, 0.6);
    bool clamped = true;
    const double shift = mg::align_shift(rf, lh, lf, rh, com, 0.5, &clamped);
    EXPECT_FALSE(clamped);
    const Eigen::Vector2d p = (com + a * shift).head<2>();
    const Eigen::Vector2d a1 = (lf - rh).head<2>().normalized();
    const double d_new = a1.x() * (p.y() - rh.y()) - a1.y() * (p.x() - rh.x());
    EXPECT_NEAR(d_new, 0.0, 1e-12) << "CoM " << along << " m along the line";
  }
  // a CoM off the stance line counts where it projects onto it
  const Eigen::Vector3d on = lh + a * 0.35, off = on + 0.004 * Eigen::Vector3d(-a.y(), a.x(), 0.0);
  EXPECT_NEAR(mg::align_shift(rf, lh, lf, rh, on, 0.5), mg::align_shift(rf, lh, lf, rh, off, 0.5), 1e-12);
}

TEST(AlignShift, IsClampedAndZeroForParallelLines) {
  const Eigen::Vector3d rf(0.35, -0.015, 0.6), lh(-0.35, 0.015, 0.6);
  const Eigen::Vector3d lf(0.55, 0.015, 0.6), rh(-0.15, -0.02, 0.6);
  const Eigen::Vector3d com(0.0, 0.0, 1.2);
  bool clamped = false;
  const double free = mg::align_shift(rf, lh, lf, rh, com, 1.0, &clamped);
  ASSERT_FALSE(clamped);
  ASSERT_GT(std::abs(free), 0.01);
  EXPECT_NEAR(mg::align_shift(rf, lh, lf, rh, com, 0.01, &clamped), std::copysign(0.01, free), 1e-15);
  EXPECT_TRUE(clamped);
  // the new line parallel to the stance line, 1 cm beside it: no shift helps
  const Eigen::Vector3d side(0, 0.01, 0);
  EXPECT_EQ(mg::align_shift(rf, lh, rf + side, lh + side, com, 1.0, &clamped), 0.0);
  EXPECT_TRUE(clamped);
}

// In the walk: at every lift-off the CoM, on the old stance line, is where
// the new stance line crosses it (with the alignment; without it the next
// pair takes the CoM mm off its line).
TEST(LineWalk, EachLiftOffFindsTheComOnTheNewLine) {
  auto worst = [](double align_s) {
    mg::LineWalkParams p = walk_params(0.8);
    p.align_s = align_s;
    IdealRobot robot;
    mg::LineWalk w(model(), p, {});
    mg::WalkMode last = mg::WalkMode::FullStance;
    hl::StancePair last_pair = p.first_pair;
    double worst_d = 0.0;
    int lift_offs = 0;
    for (double t = 0; t < 60 && !(w.mode() == mg::WalkMode::Done && t > 1.0); t += 0.004) {
      const mg::WalkInput in = robot.input(t);
      const mg::MotionOutput& out = w.step(in);
      if (w.mode() == mg::WalkMode::LiftOff && last != mg::WalkMode::LiftOff && lift_offs++ > 0) {
        // the CoM projected onto the old pair's line, against the new pair's line
        const hl::StanceLegs old_legs = hl::stance_legs(last_pair), new_legs = hl::stance_legs(w.pair());
        const Eigen::Vector3d f0 = in.feet_world[hm::leg_index(old_legs.front)],
                              h0 = in.feet_world[hm::leg_index(old_legs.hind)];
        const Eigen::Vector3d f1 = in.feet_world[hm::leg_index(new_legs.front)],
                              h1 = in.feet_world[hm::leg_index(new_legs.hind)];
        const Eigen::Vector2d a0 = (f0 - h0).head<2>().normalized(), a1 = (f1 - h1).head<2>().normalized();
        const Eigen::Vector2d c = h0.head<2>() + a0 * a0.dot((in.com_world - h0).head<2>());
        const double d = a1.x() * (c.y() - h1.y()) - a1.y() * (c.x() - h1.x());
        worst_d = std::max(worst_d, std::abs(d));
      }
      last = w.mode();
      last_pair = w.pair();
      robot.follow(out);
    }
    EXPECT_GE(lift_offs, 4);
    EXPECT_EQ(w.counters().align_clamped, 0u);
    return worst_d;
  };
  const double aligned = worst(0.4), unaligned = worst(0.0);
  EXPECT_LT(aligned, 5e-4);  // the ideal robot's feet sink a little at each contact
  EXPECT_GT(unaligned, aligned);
}

TEST(LineWalk, TouchDownWithoutContactTimesOutAndIsCounted) {
  mg::LineWalkParams p = walk_params(0.2);
  const WalkRun r = walk(p, 30.0, true, false);
  EXPECT_EQ(r.final_mode, mg::WalkMode::Done);
  EXPECT_EQ(r.counters.touch_down_timeouts, 1u);
}

TEST(LineWalk, ZeroDistanceStaysInFullStance) {
  const WalkRun r = walk(walk_params(0.0), 5.0);
  EXPECT_EQ(r.final_mode, mg::WalkMode::Done);
  for (int m : r.modes) EXPECT_EQ(m, 0);
}

TEST(LineWalk, InconsistentParametersAreRejected) {
  auto bad = [](auto edit) {
    mg::LineWalkParams p = walk_params(1.0);
    edit(p);
    EXPECT_THROW(mg::LineWalk(model(), p, {}), std::invalid_argument);
  };
  bad([](mg::LineWalkParams& p) { p.step_m = 0; });
  bad([](mg::LineWalkParams& p) { p.distance_m = -1; });
  bad([](mg::LineWalkParams& p) { p.move_s = 0; });
  bad([](mg::LineWalkParams& p) { p.lift_m = -0.1; });
  bad([](mg::LineWalkParams& p) { p.foot_x_base = {-0.3, 0.3}; });
  bad([](mg::LineWalkParams& p) { p.step_m = 2.0; });
  bad([](mg::LineWalkParams& p) { p.align_s = -0.1; });
  bad([](mg::LineWalkParams& p) { p.balanced_max_L = std::nan(""); });
  bad([](mg::LineWalkParams& p) { p.settled_max_external_moment = -1.0; });
  bad([](mg::LineWalkParams& p) { p.min_stagger_m = -0.01; });
  bad([](mg::LineWalkParams& p) { p.touch_down_hold_depth_m = std::numeric_limits<double>::quiet_NaN(); });
  mg::MotionParams preview;
  preview.preview_samples = 0;
  EXPECT_THROW(mg::LineWalk(model(), walk_params(1.0), preview), std::invalid_argument);
}

}  // namespace
