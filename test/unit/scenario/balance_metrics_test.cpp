// hyq::scenario::BalanceMetrics and DisturbanceMetrics: time balanced, the
// CoM's distance to the support line from ground truth, what ends a
// balance (a swing foot down, a fall), and the push levels survived.
#include <gtest/gtest.h>

#include <string>

#include "hyq/scenario/metrics.hpp"

namespace sc = hyq::scenario;

namespace {

constexpr std::uint64_t ns(double t_s) { return static_cast<std::uint64_t>(t_s * 1e9 + 0.5); }
double num(const sc::Metrics& m, const std::string& k) { return std::get<double>(m.at(k)); }

// Balancing on RF-LH (stance pair 2): RF at (0.4, -0.2), LH at (-0.4, 0.2);
// the line through them passes the origin. LF and RH are lifted.
sc::TruthSample on_rf_lh(double t_s, const Eigen::Vector3d& com) {
  sc::TruthSample s;
  s.stamp_ns = ns(t_s);
  s.base_position = {0.0, 0.0, 0.6};
  s.com_position = com;
  s.feet_position = {Eigen::Vector3d(0.4, 0.2, 0.1), Eigen::Vector3d(0.4, -0.2, 0.02), Eigen::Vector3d(-0.4, 0.2, 0.02),
                     Eigen::Vector3d(-0.4, -0.2, 0.1)};
  s.foot_contact = {false, true, true, false};
  return s;
}

sc::BalancerSample balancing(double t_s) {
  sc::BalancerSample b;
  b.stamp_ns = ns(t_s);
  b.mode = sc::BalanceMetrics::kModeBalance;
  b.stance_pair = 2;
  return b;
}

// The unit normal of the RF-LH line in the ground plane: the line's
// direction is (0.8, -0.4), so a CoM at d * (0.4, 0.8)/|.| is d off it.
Eigen::Vector3d off_line(double d) {
  return Eigen::Vector3d(0.4, 0.8, 0.0).normalized() * d + Eigen::Vector3d(0, 0, 0.55);
}

}  // namespace

TEST(BalanceMetrics, CountsTheTimeBalancedAndTheCoMsDistanceAfterSettling) {
  sc::BalanceMetrics b(1.0, 0.3);
  b.add_balancer(balancing(0.0));
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    // 5 mm off the line while settling, 2 mm after
    b.add_truth(on_rf_lh(t, off_line(t < 1.0 ? 0.005 : 0.002)));
  }
  sc::Metrics m;
  b.write(m);
  EXPECT_NEAR(num(m, "balanced_s"), 3.0, 1e-6);
  EXPECT_NEAR(num(m, "max_com_line_distance_m"), 0.002, 1e-9);
  EXPECT_EQ(num(m, "balance_stretches"), 1.0);
  EXPECT_EQ(num(m, "swing_foot_contacts"), 0.0);
  EXPECT_EQ(num(m, "non_foot_contacts"), 0.0);
}

TEST(BalanceMetrics, ASwingFootDownEndsTheBalancedTimeAndIsCounted) {
  sc::BalanceMetrics b(1.0, 0.3);
  b.add_balancer(balancing(0.0));
  for (int k = 0; k <= 300; ++k) {
    sc::TruthSample s = on_rf_lh(0.01 * k, off_line(0.001));
    if (k == 150 || k == 151) s.foot_contact[0] = true;  // LF touches at 1.5 s
    b.add_truth(s);
  }
  sc::Metrics m;
  b.write(m);
  EXPECT_NEAR(num(m, "balanced_s"), 1.49, 1e-6);  // to the last sample before the touch, not resumed
  EXPECT_EQ(num(m, "swing_foot_contacts"), 2.0);
}

TEST(BalanceMetrics, ALowTrunkIsAFallAndNothingIsBalancedWithoutTheBalancer) {
  sc::BalanceMetrics b(0.0, 0.3);
  sc::TruthSample low = on_rf_lh(0.5, off_line(0.0));
  low.base_position.z() = 0.2;
  b.add_truth(on_rf_lh(0.0, off_line(0.0)));
  b.add_truth(low);
  sc::Metrics m;
  b.write(m);
  EXPECT_EQ(num(m, "balanced_s"), 0.0);  // the balancer never reported BALANCE
  EXPECT_EQ(num(m, "balance_stretches"), 0.0);
}

TEST(BalanceMetrics, AStretchEndsWhenTheBalancerStopsBalancing) {
  sc::BalanceMetrics b(0.0, 0.3);
  b.add_balancer(balancing(0.0));
  sc::BalancerSample refused = balancing(1.0);
  refused.mode = 4;
  b.add_balancer(refused);
  b.add_balancer(balancing(1.5));
  for (int k = 0; k <= 200; ++k) b.add_truth(on_rf_lh(0.01 * k, off_line(0.0)));
  sc::Metrics m;
  b.write(m);
  EXPECT_EQ(num(m, "balance_stretches"), 2.0);
  EXPECT_NEAR(num(m, "balanced_s"), 1.5, 0.02);  // 0-1 s and 1.5-2 s
}

TEST(DisturbanceMetrics, TheLastLevelSurvivedIsTheOneBeforeTheFirstFailure) {
  std::vector<sc::ForceLevel> levels{{2.5, ns(0), ns(10)}, {5.0, ns(10), ns(20)}, {7.5, ns(20), ns(30)}};
  sc::DisturbanceMetrics d(levels, 0.3, 2.0);
  for (int k = 0; k <= 300; ++k) d.add_balancer(balancing(0.1 * k));
  for (int k = 0; k <= 300; ++k) {
    sc::TruthSample s = on_rf_lh(0.1 * k, off_line(0.0));
    if (k == 250) s.base_position.z() = 0.2;  // fell during the 7.5 N level
    d.add_truth(s);
  }
  sc::Metrics m;
  d.write(m);
  EXPECT_EQ(num(m, "max_force_n"), 5.0);
  EXPECT_EQ(num(m, "levels_survived"), 2.0);
  EXPECT_EQ(num(m, "levels"), 3.0);
}

TEST(DisturbanceMetrics, ALevelNotRunToItsEndIsNotSurvivedNorIsOneWithASwingFootDown) {
  std::vector<sc::ForceLevel> levels{{2.5, ns(0), ns(10)}, {5.0, ns(10), ns(20)}};
  {
    sc::DisturbanceMetrics d(levels, 0.3, 2.0);
    for (int k = 0; k <= 150; ++k) {  // the run stops at 15 s
      d.add_balancer(balancing(0.1 * k));
      d.add_truth(on_rf_lh(0.1 * k, off_line(0.0)));
    }
    sc::Metrics m;
    d.write(m);
    EXPECT_EQ(num(m, "max_force_n"), 2.5);
  }
  {
    sc::DisturbanceMetrics d(levels, 0.3, 2.0);
    for (int k = 0; k <= 200; ++k) {
      d.add_balancer(balancing(0.1 * k));
      sc::TruthSample s = on_rf_lh(0.1 * k, off_line(0.0));
      if (k == 5) s.foot_contact[3] = true;  // RH down in the first level
      d.add_truth(s);
    }
    sc::Metrics m;
    d.write(m);
    EXPECT_EQ(num(m, "max_force_n"), 0.0);
    EXPECT_EQ(num(m, "levels_survived"), 0.0);
  }
}

TEST(StandMetrics, AStateSentAgainIsOneStamp) {
  sc::StandMetrics s(0.0, 0.3);
  sc::TruthSample t = on_rf_lh(0.0, off_line(0.0));
  s.add(t);
  s.add(t);  // the backend's first state, repeated until answered
  t.stamp_ns = ns(0.001);
  s.add(t);
  sc::Metrics m;
  s.write(m);
  EXPECT_EQ(num(m, "ground_truth_samples"), 3.0);
  EXPECT_EQ(num(m, "ground_truth_stamps"), 2.0);
}
