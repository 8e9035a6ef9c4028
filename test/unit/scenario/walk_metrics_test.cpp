// hyq::scenario::WalkMetrics: the walk's time and steps from the
// motion modes, feet off the bridge's top, crossing, the largest |L_dot| per
// mode, and the stance legs' distance from their joint limits.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hyq/scenario/metrics.hpp"

namespace sc = hyq::scenario;

namespace {

constexpr std::uint64_t ns(double t_s) { return static_cast<std::uint64_t>(t_s * 1e9 + 0.5); }

// modes FS, LO14, MAL23, LI14, TD14, LO23, ... as the motion generator numbers them
enum Mode { FS = 0, LO14 = 1, MAL23 = 2, LI14 = 3, TD14 = 4, LO23 = 5 };

sc::BridgeGeometry bridge() {
  sc::BridgeGeometry b;
  b.start_x = 0.0;
  b.length = 1.5;
  b.width = 0.06;
  b.height = 0.6;
  b.foot_radius = 0.02175;  // HyQ's
  return b;
}

// all four feet touching the top at the given x (left feet at +y, right at -y)
sc::TruthSample feet_at(double t_s, double x, double y = 0.015) {
  sc::TruthSample s;
  s.stamp_ns = ns(t_s);
  s.base_position = {x, 0.0, 1.19};
  for (int f = 0; f < 4; ++f) {
    s.foot_contact[f] = true;
    s.feet_position[f] = {x, (f % 2 == 0) ? y : -y, 0.6 + 0.02175};
  }
  return s;
}

// A short walk: FS until 1 s, one step (LO14 .. TD14), LO23 from 4 s, the
// final FullStance at 6 s.
sc::WalkMetrics short_walk() {
  sc::WalkMetrics w(bridge(), 0.9);
  const std::pair<double, int> modes[] = {{0.0, FS},   {1.0, LO14}, {1.5, MAL23}, {2.5, LI14},
                                          {3.0, TD14}, {4.0, LO23}, {6.0, FS}};
  for (const auto& [t, m] : modes) w.add_mode({ns(t), m});
  return w;
}

double num(const sc::Metrics& m, const std::string& k) { return std::get<double>(m.at(k)); }

TEST(WalkMetrics, TimeRunsFromTheFirstLiftOffToTheFinalFullStance) {
  sc::WalkMetrics w = short_walk();
  w.add_truth(feet_at(0.0, -0.5));
  w.add_truth(feet_at(6.5, 1.8));
  sc::Metrics m;
  w.write(m);
  EXPECT_NEAR(num(m, "time_s"), 5.0, 1e-9);
  EXPECT_TRUE(std::get<bool>(m.at("walk_finished")));
  EXPECT_EQ(num(m, "steps"), 1.0);
  EXPECT_EQ(num(m, "cycles"), 0.5);
  EXPECT_TRUE(std::get<bool>(m.at("crossed")));
  EXPECT_EQ(num(m, "foot_off_bridge"), 0.0);
}

TEST(WalkMetrics, AFootBeyondTheTopsEdgeOverThePitCountsOnceAndSetsTheMargin) {
  sc::WalkMetrics w = short_walk();
  w.add_truth(feet_at(1.0, 0.5, 0.02));   // 1 cm from the edge
  w.add_truth(feet_at(1.1, 0.5, 0.035));  // off: beyond the 3 cm half width
  w.add_truth(feet_at(1.2, 0.5, 0.035));  // the same episode
  w.add_truth(feet_at(1.3, 0.5, 0.02));
  sc::Metrics m;
  w.write(m);
  EXPECT_EQ(num(m, "foot_off_bridge"), 4.0);  // one episode for each of the four feet
  EXPECT_NEAR(num(m, "foot_edge_margin_min_m"), -0.005, 1e-9);
  EXPECT_FALSE(std::get<bool>(m.at("crossed")));  // ended over the pit
}

TEST(WalkMetrics, SamplesWithTwoLegsTouchingAreCounted) {
  sc::WalkMetrics w = short_walk();
  for (int k = 0; k < 5; ++k) {
    sc::TruthSample s = feet_at(2.0 + 0.001 * k, 0.5);
    s.self_contact = k == 1 || k == 2;
    w.add_truth(s);
  }
  sc::Metrics m;
  w.write(m);
  EXPECT_EQ(num(m, "self_contacts"), 2.0);
  EXPECT_EQ(num(m, "non_foot_contacts"), 0.0);  // the world's, not the robot's own
}

TEST(WalkMetrics, LDotPeaksAreKeptPerMotionMode) {
  sc::WalkMetrics w = short_walk();
  auto bal = [](double t, double L_dot) {
    sc::BalancerSample b;
    b.stamp_ns = ns(t);
    b.stance_pair = 2;
    b.L_dot = L_dot;
    return b;
  };
  w.add_balancer(bal(1.2, -3.0));  // LO14
  w.add_balancer(bal(1.4, 2.0));
  w.add_balancer(bal(2.0, 0.5));   // MAL23
  w.add_balancer(bal(4.5, -1.5));  // LO23
  sc::Metrics m;
  w.write(m);
  EXPECT_EQ(num(m, "max_abs_L_dot_LO14"), 3.0);
  EXPECT_EQ(num(m, "max_abs_L_dot_MAL23"), 0.5);
  EXPECT_EQ(num(m, "max_abs_L_dot_LO23"), 1.5);
  EXPECT_EQ(m.count("max_abs_L_dot_TD14"), 0u);
}

TEST(WalkMetrics, StanceJointMarginIsTheClosestStanceJointToItsLimitWhileWalking) {
  sc::WalkMetrics w = short_walk();
  sc::JointLimits limits;
  for (int i = 0; i < 12; ++i) {
    limits.lower[i] = -1.0;
    limits.upper[i] = 0.5;
  }
  w.set_joint_limits(limits);
  auto bal = [](double t, int pair) {
    sc::BalancerSample b;
    b.stamp_ns = ns(t);
    b.stance_pair = pair;
    return b;
  };
  w.add_balancer(bal(0.5, 2));  // RF-LH (legs 1, 2) ...
  w.add_balancer(bal(4.0, 1));  // ... then LF-RH (legs 0, 3)
  auto joints = [](double t, int index, double q) {
    sc::JointSample j;
    j.stamp_ns = ns(t);
    j.q.fill(0.0);
    j.q[index] = q;
    return j;
  };
  w.add_joints(joints(0.5, 3, 0.49));   // rf_haa 0.01 from its stop, but before the first lift-off
  w.add_joints(joints(2.0, 0, 0.45));   // lf_haa: a swing leg then, not counted
  w.add_joints(joints(2.5, 6, 0.40));   // lh_haa: stance, 0.1 from its stop
  w.add_joints(joints(4.5, 9, 0.42));   // rh_haa: stance after the change of pair, 0.08
  w.add_joints(joints(4.6, 4, -0.95));  // rf_hfe: swing now, not counted
  w.add_joints(joints(6.5, 9, 0.49));   // after the final FullStance, not counted
  sc::Metrics m;
  w.write(m);
  EXPECT_NEAR(num(m, "stance_joint_limit_margin_min_rad"), 0.08, 1e-12);
  EXPECT_EQ(std::get<std::string>(m.at("stance_joint_limit_margin_joint")), "rh_haa");
  EXPECT_NEAR(num(m, "stance_joint_limit_margin_at_s"), 4.5, 1e-9);
}

TEST(WalkMetrics, NoJointMarginWithoutLimits) {
  sc::WalkMetrics w = short_walk();
  sc::JointSample j;
  j.stamp_ns = ns(2.0);
  w.add_joints(j);
  sc::Metrics m;
  w.write(m);
  EXPECT_EQ(m.count("stance_joint_limit_margin_min_rad"), 0u);
}

}  // namespace

TEST(WalkMetrics, SwingFeetOnTheGroundAreCountedPerModeAndWhileMoving) {
  sc::WalkMetrics w = short_walk();  // LO14 1 s, MAL23 1.5 s, LI14 2.5 s, TD14 3 s, LO23 4 s
  auto at = [](double t, bool lf, bool rf, bool lh, bool rh) {
    sc::TruthSample s = feet_at(t, 0.5);
    s.foot_contact = {lf, rf, lh, rh};
    return s;
  };
  w.add_truth(at(1.2, true, true, true, true));    // LO14: LF and RH still down (lifting)
  w.add_truth(at(2.0, false, true, true, false));  // MAL23: only the stance feet
  w.add_truth(at(2.1, true, true, true, false));   // MAL23: LF brushes the bridge
  w.add_truth(at(2.7, false, true, true, true));   // LI14: RH brushes
  w.add_truth(at(3.5, true, true, true, true));    // TD14: landed
  w.add_truth(at(4.5, true, true, true, true));    // LO23: RF and LH still down
  sc::Metrics m;
  w.write(m);
  EXPECT_EQ(num(m, "swing_foot_contacts_LO14"), 1.0);
  EXPECT_EQ(num(m, "swing_foot_contacts_MAL23"), 1.0);
  EXPECT_EQ(num(m, "swing_foot_contacts_LI14"), 1.0);
  EXPECT_EQ(num(m, "swing_foot_contacts_TD14"), 1.0);
  EXPECT_EQ(num(m, "swing_foot_contacts_LO23"), 1.0);
  EXPECT_EQ(num(m, "swing_foot_contacts_moving"), 2.0);
}
