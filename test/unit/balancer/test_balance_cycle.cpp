// hyq::balancer::BalanceCycle: which mode a balancer cycle is in and what it
// commands (full-stance hold, balancing, repeating the last reference), and
// the encoder-rate filter.
#include "hyq/balancer/balance_cycle.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace {

using hb::CycleMode;
constexpr std::uint64_t kMs = 1'000'000;

hb::CycleBaseState base_of(const hm::ConfigVector& q, bool usable) {
  hb::CycleBaseState b;
  b.usable = usable;
  b.position = q.head<3>();
  b.orientation = hm::base_quaternion(q).normalized();
  b.contact = {true, true, true, true};
  return b;
}

// Balance on `pair`, holding the motion coordinates of q.
hb::CycleCommand balance_on(hb::StancePair pair, const hm::ConfigVector& q) {
  hb::CycleCommand c;
  c.present = true;
  c.pair = pair;
  c.preview.count = 1;
  c.preview.dt = 0.004;
  c.y_m_ref = hb::virtual_coordinates(btest::line_of(q, pair), pair, q).tail<hb::kNumMotion>();
  return c;
}

struct BalanceCycleTest : ::testing::Test {
  hb::BalanceCycle cycle{btest::hyq_model(), hb::BalancerParams{}, 4 * kMs};
  hm::ConfigVector q = btest::home_stance(hb::StancePair::RF_LH);
  hm::JointVector joints() const { return q.tail<hm::kNumJoints>(); }
};

TEST_F(BalanceCycleTest, WithoutACommandItHoldsThePostureOfTheEntryIntoFullStance) {
  const hm::JointVector entry = joints();
  const auto& a = cycle.step(0, entry, hm::JointVector::Zero(), base_of(q, true), {});
  EXPECT_EQ(a.mode, CycleMode::full_stance);
  EXPECT_TRUE(a.mode_changed);
  EXPECT_FALSE(a.balancing);
  EXPECT_EQ(a.q_des, entry);
  EXPECT_GT(a.tau_ff.norm(), 1.0);  // gravity compensation over four feet
  const hm::JointVector sagged = entry + hm::JointVector::Constant(0.01);
  const auto& b = cycle.step(4 * kMs, sagged, hm::JointVector::Zero(), base_of(q, true), {});
  EXPECT_FALSE(b.mode_changed);
  EXPECT_EQ(b.q_des, entry);  // the entry's posture, not the measured one
}

TEST_F(BalanceCycleTest, ABalanceCommandWaitsForAUsableBaseState) {
  const auto& a =
      cycle.step(0, joints(), hm::JointVector::Zero(), base_of(q, false), balance_on(hb::StancePair::RF_LH, q));
  EXPECT_EQ(a.mode, CycleMode::full_stance);
  EXPECT_FALSE(a.repeat_last);
  EXPECT_EQ(hb::describe(a), "full stance (no converged base state yet)");
  const auto& b =
      cycle.step(4 * kMs, joints(), hm::JointVector::Zero(), base_of(q, true), balance_on(hb::StancePair::RF_LH, q));
  EXPECT_EQ(b.mode, CycleMode::balance);
  EXPECT_TRUE(b.mode_changed);
  EXPECT_TRUE(b.valid);
  ASSERT_NE(b.balancer, nullptr);
  EXPECT_EQ(hb::describe(b), "balancing on RF_LH");
  EXPECT_EQ(b.stance, hb::stance_set(hb::StancePair::RF_LH));
}

TEST_F(BalanceCycleTest, ABaseStateLostWhileBalancingRepeatsTheLastReference) {
  cycle.step(0, joints(), hm::JointVector::Zero(), base_of(q, true), balance_on(hb::StancePair::RF_LH, q));
  const auto& a =
      cycle.step(4 * kMs, joints(), hm::JointVector::Zero(), base_of(q, false), balance_on(hb::StancePair::RF_LH, q));
  EXPECT_TRUE(a.repeat_last);
  cycle.reset();  // a new backend: nothing balanced in it yet
  const auto& b =
      cycle.step(8 * kMs, joints(), hm::JointVector::Zero(), base_of(q, false), balance_on(hb::StancePair::RF_LH, q));
  EXPECT_FALSE(b.repeat_last);
  EXPECT_EQ(b.mode, CycleMode::full_stance);
  EXPECT_TRUE(b.mode_changed);
}

TEST_F(BalanceCycleTest, TheMotionPhaseNamesTheBalancingMode) {
  hb::CycleCommand lift = balance_on(hb::StancePair::RF_LH, q);
  lift.phase = hb::MotionPhase::lift_off;
  EXPECT_EQ(cycle.step(0, joints(), hm::JointVector::Zero(), base_of(q, true), lift).mode, CycleMode::lift_off);
  hb::CycleCommand land = lift;
  land.phase = hb::MotionPhase::touch_down;
  const auto& c = cycle.step(4 * kMs, joints(), hm::JointVector::Zero(), base_of(q, true), land);
  EXPECT_EQ(c.mode, CycleMode::touch_down);
  EXPECT_EQ(hb::describe(c), "touching down, balancing on RF_LH");
}

TEST_F(BalanceCycleTest, AnInvalidPostureIsRefusedAndNotValid) {
  hm::JointVector bad = joints();
  bad.setConstant(std::nan(""));
  const auto& c = cycle.step(0, bad, hm::JointVector::Zero(), base_of(q, true), balance_on(hb::StancePair::RF_LH, q));
  EXPECT_EQ(c.mode, CycleMode::refused);
  EXPECT_TRUE(c.balancing);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(hb::describe(c).rfind("refused: ", 0), 0u);
}

TEST(JointRateFilter, OffPassesTheRatesUnchanged) {
  hb::JointRateFilter f(0.0);
  const hm::JointVector qd = hm::JointVector::Constant(3.0);
  EXPECT_EQ(f.update(1 * kMs, qd, false), qd);
  EXPECT_FALSE(f.enabled());
}

TEST(JointRateFilter, TwoStagesFollowAStepWithoutOvershootAndRestartAfterAGap) {
  hb::JointRateFilter f(20.0);
  f.update(0, hm::JointVector::Zero(), false);
  double previous = 0.0;
  for (std::uint64_t k = 1; k <= 200; ++k) {
    const double y = f.update(k * kMs, hm::JointVector::Ones(), false)[0];
    EXPECT_GE(y, previous);
    EXPECT_LE(y, 1.0);
    previous = y;
  }
  EXPECT_GT(previous, 0.99);
  // a second-order low-pass at 20 Hz after 5 ms: well below the step
  hb::JointRateFilter g(20.0);
  g.update(0, hm::JointVector::Zero(), false);
  for (std::uint64_t k = 1; k <= 5; ++k) g.update(k * kMs, hm::JointVector::Ones(), false);
  EXPECT_LT(g.update(6 * kMs, hm::JointVector::Ones(), false)[0], 0.5);
  // after a 60 ms gap (a pause), a new session, or a repeated stamp: afresh
  EXPECT_EQ(g.update(70 * kMs, hm::JointVector::Constant(2.0), false)[0], 2.0);
  EXPECT_EQ(g.update(71 * kMs, hm::JointVector::Constant(3.0), true)[0], 3.0);
  EXPECT_EQ(g.update(71 * kMs, hm::JointVector::Constant(4.0), false)[0], 4.0);
}

}  // namespace
