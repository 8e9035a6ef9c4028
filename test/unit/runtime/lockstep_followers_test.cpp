// LockstepFollowers: whom a lockstep backend waits for, and when it stops.
#include "hyq/runtime/lockstep_followers.hpp"

#include <gtest/gtest.h>

namespace {

using hyq::runtime::LockstepFollowers;

LockstepFollowers::Key key(std::uint8_t k) {
  LockstepFollowers::Key out{};
  out[15] = k;
  return out;
}

constexpr std::uint64_t kMs = 1'000'000;

TEST(LockstepFollowers, NobodyIsBehindWhenNobodyReports) {
  LockstepFollowers f;
  EXPECT_EQ(f.behind(1000 * kMs, 7, 500 * kMs), nullptr);
}

TEST(LockstepFollowers, AFollowerIsBehindOnlyBeyondTheLag) {
  LockstepFollowers f;
  f.report(key(1), "hyq_estimator", 7, 100 * kMs, 0);
  EXPECT_EQ(f.behind(600 * kMs, 7, 500 * kMs), nullptr);  // exactly the lag: still fine
  const auto* late = f.behind(601 * kMs, 7, 500 * kMs);
  ASSERT_NE(late, nullptr);
  EXPECT_EQ(late->name, "hyq_estimator");
  f.report(key(1), "hyq_estimator", 7, 200 * kMs, 0);  // caught up
  EXPECT_EQ(f.behind(601 * kMs, 7, 500 * kMs), nullptr);
}

TEST(LockstepFollowers, TheSlowestOfSeveralIsFound) {
  LockstepFollowers f;
  f.report(key(1), "hyq_estimator", 7, 900 * kMs, 0);
  f.report(key(2), "hyq_recorder", 7, 300 * kMs, 0);
  EXPECT_EQ(f.size(), 2u);
  const auto* late = f.behind(1000 * kMs, 7, 500 * kMs);
  ASSERT_NE(late, nullptr);
  EXPECT_EQ(late->name, "hyq_recorder");
}

TEST(LockstepFollowers, AnotherSessionIsNotWaitedFor) {
  LockstepFollowers f;
  f.report(key(1), "hyq_estimator", 6, 100 * kMs, 0);  // still on the previous backend
  EXPECT_EQ(f.behind(5000 * kMs, 7, 500 * kMs), nullptr);
  f.report(key(1), "hyq_estimator", 7, 100 * kMs, 0);
  EXPECT_NE(f.behind(5000 * kMs, 7, 500 * kMs), nullptr);
}

TEST(LockstepFollowers, AFollowerThatLeftOrWasForgottenIsNotWaitedFor) {
  LockstepFollowers f;
  f.report(key(1), "hyq_estimator", 7, 100 * kMs, 0);
  f.report(key(2), "hyq_recorder", 7, 100 * kMs, 0);
  f.report(key(1), "hyq_estimator", 7, LockstepFollowers::kLeft, 0);
  EXPECT_EQ(f.size(), 1u);
  f.forget(key(2));
  EXPECT_EQ(f.size(), 0u);
  EXPECT_EQ(f.behind(5000 * kMs, 7, 500 * kMs), nullptr);
  f.report(key(2), "hyq_recorder", 7, 100 * kMs, 0);  // reports again: waited for again
  EXPECT_NE(f.behind(5000 * kMs, 7, 500 * kMs), nullptr);
}

TEST(LockstepFollowers, TheTimeOfTheLastReportIsKept) {
  LockstepFollowers f;
  f.report(key(1), "hyq_recorder", 7, 100 * kMs, 5);
  f.report(key(1), "hyq_recorder", 7, 150 * kMs, 9);
  const auto* late = f.behind(1000 * kMs, 7, 500 * kMs);
  ASSERT_NE(late, nullptr);
  EXPECT_EQ(late->reported_at_ns, 9u);
  EXPECT_EQ(late->stamp_ns, 150 * kMs);
}

TEST(LockstepFollowers, LeavingBeforeEverReportingAddsNobody) {
  LockstepFollowers f;
  f.report(key(3), "hyq_recorder", 7, LockstepFollowers::kLeft, 0);
  EXPECT_EQ(f.size(), 0u);
}

}  // namespace
