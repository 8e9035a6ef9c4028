// hyq::runtime::LatencyHistogram: percentiles (bin upper edges, 1 us bins)
// on data whose percentiles are known by hand.
#include <gtest/gtest.h>

#include "hyq/runtime/latency_histogram.hpp"

using hyq::runtime::LatencyHistogram;

TEST(LatencyHistogram, EmptyReportsZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(0.5), 0.0);
}

TEST(LatencyHistogram, SingleValueIsItsBinUpperEdge) {
  LatencyHistogram h;
  h.add(42.7);  // bin [42, 43)
  EXPECT_EQ(h.count(), 1u);
  EXPECT_DOUBLE_EQ(h.percentile(0.0), 43.0);
  EXPECT_DOUBLE_EQ(h.percentile(0.5), 43.0);
  EXPECT_DOUBLE_EQ(h.percentile(0.99), 43.0);
}

TEST(LatencyHistogram, MedianAndTailOfTwoClusters) {
  // 60 samples at 10.5 us, 39 at 200.2 us, 1 at 25 ms (overflow).
  LatencyHistogram h;
  for (int i = 0; i < 60; ++i) h.add(10.5);
  for (int i = 0; i < 39; ++i) h.add(200.2);
  h.add(25'000.0);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_DOUBLE_EQ(h.percentile(0.5), 11.0);  // 50th and 51st samples are in [10, 11)
  EXPECT_DOUBLE_EQ(h.percentile(0.25), 11.0);
  EXPECT_DOUBLE_EQ(h.percentile(0.75), 201.0);  // 75th/76th in [200, 201)
  EXPECT_DOUBLE_EQ(h.percentile(0.95), 201.0);
  EXPECT_GE(h.percentile(0.999), 20'000.0);  // the overflow sample: beyond the last bin
}

TEST(LatencyHistogram, UniformData) {
  // one sample in each of the bins 0..999 (values k + 0.5)
  LatencyHistogram h;
  for (int k = 0; k < 1000; ++k) h.add(k + 0.5);
  // 0.505 * 1000 = 505 samples lie below 505, 506 below 506: the q-quantile of
  // k + 0.5 at a non-integer q N is sample number ceil(q N), bin floor(q N).
  EXPECT_DOUBLE_EQ(h.percentile(0.5055), 506.0);
  EXPECT_DOUBLE_EQ(h.percentile(0.9995), 1000.0);
  EXPECT_DOUBLE_EQ(h.percentile(0.0005), 1.0);
}

TEST(LatencyHistogram, NegativeAndZeroGoToTheFirstBin) {
  LatencyHistogram h;
  h.add(-5.0);
  h.add(0.0);
  EXPECT_DOUBLE_EQ(h.percentile(0.5), 1.0);
}

TEST(LatencyHistogram, ClearForgetsEverything) {
  LatencyHistogram h;
  h.add(100);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(0.5), 0.0);
  h.add(3.2);
  EXPECT_DOUBLE_EQ(h.percentile(0.5), 4.0);
}

// BUG (reported): percentile(q) looks for the first bin whose cumulative count
// is > floor(q N), i.e. sample number floor(q N) + 1. When q N is an integer
// that is one sample too far: with 90 samples at 5 us and 10 at 100 us, 90 %
// of the samples lie below 6 us, but percentile(0.9) says 101 us. At q = 1 the
// cumulative count never exceeds N and it returns 20000 us (the histogram's
// range) whatever the data: here the maximum is in [99, 100).
TEST(LatencyHistogram, PercentileAtExactFractionAndMaximum) {
  LatencyHistogram h;
  for (int i = 0; i < 90; ++i) h.add(5.0);
  for (int i = 0; i < 10; ++i) h.add(99.5);
  EXPECT_DOUBLE_EQ(h.percentile(0.9), 6.0);
  EXPECT_DOUBLE_EQ(h.percentile(1.0), 100.0);
}
