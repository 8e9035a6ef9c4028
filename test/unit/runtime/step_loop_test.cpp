// StepLoop: the step policy every periodic consumer shares (a new backend,
// the step period, the bounded lockstep wait, sync loss, the counters), with
// inputs of the test's own making in place of DDS readers.
#include "hyq/runtime/step_loop.hpp"

#include <gtest/gtest.h>
#include <spdlog/logger.h>

#include <chrono>
#include <cstdint>
#include <vector>

namespace {

using hyq::runtime::StatusBoard;
using hyq::runtime::StepInput;
using hyq::runtime::StepLoop;
using Clock = std::chrono::steady_clock;

// An input whose arrivals the test decides.
class TestInput final : public StepInput {
 public:
  explicit TestInput(const char* what) : StepInput(what) {}
  void reset(std::uint64_t session, std::uint64_t first_stamp, bool lockstep) override {
    ++resets;
    last_session = session;
    first = first_stamp;
    reset_lockstep = lockstep;
  }
  bool take(std::uint64_t) override {
    const bool delivered = arrives_on_take;
    if (delivered) present = true;
    return delivered;
  }
  bool ready(std::uint64_t) const override { return present; }
  bool wait(std::uint64_t, Clock::time_point deadline) override {
    deadlines.push_back(deadline);
    if (arrives_while_waiting) present = true;
    return present;
  }

  bool arrives_on_take = false, arrives_while_waiting = false, present = false;
  int resets = 0;
  std::uint64_t last_session = 0, first = 0;
  bool reset_lockstep = false;
  std::vector<Clock::time_point> deadlines;
};

constexpr std::uint64_t kMs = 1'000'000;

struct Fixture : ::testing::Test {
  StatusBoard status;
  spdlog::logger log{"step_loop_test"};  // no sinks: silent
};

using StepLoopTest = Fixture;

TEST_F(StepLoopTest, ANewSessionResetsEveryInputOnceAndIsReported) {
  StepLoop loop(status, log, 0.2);
  TestInput a("a"), b("b");
  loop.add(a);
  loop.add(b);
  EXPECT_FALSE(loop.started());
  EXPECT_TRUE(loop.on_session(7, 5 * kMs, true));
  EXPECT_TRUE(loop.started());
  EXPECT_FALSE(loop.on_session(7, 6 * kMs, true));
  EXPECT_EQ(a.resets, 1);
  EXPECT_EQ(b.resets, 1);
  EXPECT_EQ(a.first, 5 * kMs);
  EXPECT_TRUE(a.reset_lockstep);
  EXPECT_TRUE(loop.on_session(9, 7 * kMs, false));  // a swapped backend
  EXPECT_EQ(a.resets, 2);
  EXPECT_EQ(a.last_session, 9u);
  EXPECT_EQ(loop.session(), 9u);
}

TEST_F(StepLoopTest, StepsFallDueEveryPeriodFromTheSessionsFirstSample) {
  StepLoop loop(status, log, 0.2, 4 * kMs);
  loop.on_session(1, 10 * kMs, true);
  std::vector<std::uint64_t> due;
  for (std::uint64_t t = 10; t <= 22; ++t)
    if (loop.step_due(t * kMs)) due.push_back(t);
  EXPECT_EQ(due, (std::vector<std::uint64_t>{10, 14, 18, 22}));
  loop.on_session(2, 23 * kMs, true);  // the new backend's own timeline
  EXPECT_TRUE(loop.step_due(23 * kMs));
  EXPECT_FALSE(loop.step_due(24 * kMs));
}

TEST_F(StepLoopTest, ARealTimeStepNeverWaits) {
  StepLoop loop(status, log, 0.2);
  TestInput a("a");
  loop.add(a);
  loop.on_session(1, 0, false);
  loop.gather(kMs, false);
  EXPECT_TRUE(a.deadlines.empty());
  EXPECT_EQ(status.counter("input_waits"), 0u);
}

TEST_F(StepLoopTest, ALockstepStepWaitsForADueInputUnderOneDeadline) {
  StepLoop loop(status, log, 0.2);
  TestInput a("a"), b("b"), c("c");
  a.arrives_while_waiting = b.arrives_while_waiting = true;
  c.arrives_on_take = true;  // already there: not waited for
  loop.add(a);
  loop.add(b);
  loop.add(c);
  loop.on_session(1, 0, true);
  const auto before = Clock::now();
  loop.gather(kMs, true);
  ASSERT_EQ(a.deadlines.size(), 1u);
  ASSERT_EQ(b.deadlines.size(), 1u);
  EXPECT_TRUE(c.deadlines.empty());
  EXPECT_EQ(a.deadlines[0], b.deadlines[0]);
  EXPECT_GE(a.deadlines[0], before + std::chrono::milliseconds(200));
  EXPECT_EQ(status.counter("input_waits"), 2u);
  EXPECT_EQ(status.counter("input_wait_timeouts"), 0u);
}

TEST_F(StepLoopTest, AnInputThatTimesOutIsNotWaitedForAgainUntilItDelivers) {
  StepLoop loop(status, log, 0.0);
  TestInput a("a");
  loop.add(a);
  loop.on_session(1, 0, true);
  loop.gather(1 * kMs, true);
  EXPECT_TRUE(a.sync_lost());
  EXPECT_EQ(status.counter("input_wait_timeouts"), 1u);
  loop.gather(2 * kMs, true);  // a dead producer costs one timeout, not one per step
  loop.gather(3 * kMs, true);
  EXPECT_EQ(a.deadlines.size(), 1u);
  EXPECT_EQ(status.counter("input_waits"), 1u);
  a.arrives_on_take = true;  // it is back
  loop.gather(4 * kMs, true);
  EXPECT_FALSE(a.sync_lost());
  a.arrives_on_take = false;
  a.present = false;
  loop.gather(5 * kMs, true);  // waited for again
  EXPECT_EQ(a.deadlines.size(), 2u);
}

TEST_F(StepLoopTest, ANewSessionBringsALostInputBackInSync) {
  StepLoop loop(status, log, 0.0);
  TestInput a("a");
  loop.add(a);
  loop.on_session(1, 0, true);
  loop.gather(kMs, true);
  ASSERT_TRUE(a.sync_lost());
  loop.on_session(2, 2 * kMs, true);
  EXPECT_FALSE(a.sync_lost());
}

TEST_F(StepLoopTest, SteppedCountsTheSteps) {
  StepLoop loop(status, log, 0.2);
  loop.on_session(1, 0, true);
  loop.stepped(kMs, hyq::runtime::wall_ns());
  loop.stepped(2 * kMs, hyq::runtime::wall_ns());
  EXPECT_EQ(status.counter("steps"), 2u);
}

}  // namespace
