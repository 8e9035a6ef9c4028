// hyq::runtime::LoopStats against hand-computed means, maxima and sample
// standard deviations.
#include <gtest/gtest.h>

#include <cmath>

#include "hyq/runtime/loop_stats.hpp"

using hyq::runtime::LoopStats;

TEST(LoopStats, EmptyIsAllZero) {
  LoopStats s;
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.period_mean_us(), 0.0);
  EXPECT_EQ(s.period_max_us(), 0.0);
  EXPECT_EQ(s.jitter_std_us(), 0.0);
  EXPECT_EQ(s.exec_mean_us(), 0.0);
}

TEST(LoopStats, PeriodMeanMaxAndJitterOfKnownStamps) {
  // periods 1000, 2000, 1000 us: mean 4000/3, max 2000,
  // sample variance ((1/3)^2 + (2/3)^2 + (1/3)^2) * 1e6 / 2 = 1e6 / 3
  LoopStats s;
  s.add(0, 10);
  s.add(1'000'000, 20);
  s.add(3'000'000, 30);
  s.add(4'000'000, 40);
  EXPECT_EQ(s.count(), 4u);
  EXPECT_EQ(s.last_stamp_ns(), 4'000'000u);
  EXPECT_NEAR(s.period_mean_us(), 4000.0 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.period_max_us(), 2000.0);
  EXPECT_NEAR(s.jitter_std_us(), std::sqrt(1e6 / 3.0), 1e-9);  // 577.35...
}

TEST(LoopStats, ExecMeanAndMax) {
  LoopStats s;
  s.add(0, 10);
  s.add(1000, 50);
  s.add(2000, 30);
  EXPECT_DOUBLE_EQ(s.exec_mean_us(), 30.0);
  EXPECT_DOUBLE_EQ(s.exec_max_us(), 50.0);
}

TEST(LoopStats, ConstantPeriodHasZeroJitter) {
  LoopStats s;
  for (std::uint64_t k = 0; k < 1000; ++k) s.add(1'000'000'000'000ull + k * 1'000'000ull, 1.0);
  EXPECT_NEAR(s.period_mean_us(), 1000.0, 1e-9);
  EXPECT_NEAR(s.jitter_std_us(), 0.0, 1e-9);
}

TEST(LoopStats, OnePeriodHasZeroJitter) {
  LoopStats s;
  s.add(0, 1);
  s.add(5'000, 1);
  EXPECT_DOUBLE_EQ(s.period_mean_us(), 5.0);
  EXPECT_EQ(s.jitter_std_us(), 0.0);
}

TEST(LoopStats, RepeatedOrEarlierStampAddsNoPeriod) {
  LoopStats s;
  s.add(2'000'000, 1);
  s.add(2'000'000, 1);  // same stamp
  s.add(1'000'000, 1);  // earlier (robot time reset)
  EXPECT_EQ(s.count(), 3u);
  EXPECT_EQ(s.period_mean_us(), 0.0);
  s.add(1'500'000, 1);  // 500 us after the last stamp seen
  EXPECT_DOUBLE_EQ(s.period_mean_us(), 500.0);
}

TEST(LoopStats, RestartPeriodSkipsTheGap) {
  LoopStats s;
  s.add(0, 1);
  s.add(1'000'000, 1);
  s.restart_period();
  s.add(9'000'000, 1);  // the 8 ms gap is not a period
  s.add(10'000'000, 1);
  EXPECT_DOUBLE_EQ(s.period_mean_us(), 1000.0);
  EXPECT_DOUBLE_EQ(s.period_max_us(), 1000.0);
  EXPECT_EQ(s.count(), 4u);
}
