// hyq::runtime::StatusBoard: counters, gauges, state and filling a
// hyq::msg::Status.
#include <gtest/gtest.h>

#include <hyq/msgs/Status.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "hyq/runtime/status.hpp"

using hyq::runtime::ProcessState;
using hyq::runtime::StatusBoard;

TEST(StatusBoard, CountersIncrementByIdAndReadByName) {
  StatusBoard b;
  const auto rejected = b.add_counter("rejected");
  const auto missed = b.add_counter("missed");
  EXPECT_NE(rejected, missed);
  b.increment(rejected);
  b.increment(rejected, 4);
  b.increment(missed);
  EXPECT_EQ(b.counter(rejected), 5u);
  EXPECT_EQ(b.counter("rejected"), 5u);
  EXPECT_EQ(b.counter("missed"), 1u);
  EXPECT_EQ(b.counter("unknown"), 0u);
}

TEST(StatusBoard, SetOverwritesAGauge) {
  StatusBoard b;
  const auto g = b.add_counter("rt_p99_ns");
  b.increment(g, 10);
  b.set(g, 3);
  EXPECT_EQ(b.counter(g), 3u);
}

TEST(StatusBoard, SeventeenthCounterThrows) {
  StatusBoard b;
  for (std::size_t i = 0; i < StatusBoard::kMaxCounters; ++i) b.add_counter("c" + std::to_string(i));
  EXPECT_THROW(b.add_counter("one too many"), std::logic_error);
}

TEST(StatusBoard, StateStartsAsStartingAndCanBeSet) {
  StatusBoard b;
  EXPECT_EQ(b.state(), ProcessState::starting);
  b.set_state(ProcessState::degraded, "watchdog");
  EXPECT_EQ(b.state(), ProcessState::degraded);
  EXPECT_STREQ(hyq::runtime::to_string(ProcessState::degraded), "degraded");
}

TEST(StatusBoard, FillCopiesEverything) {
  StatusBoard b;
  const auto a = b.add_counter("alpha");
  const auto z = b.add_counter("zeta");
  b.increment(a, 2);
  b.set(z, 99);
  b.set_state(ProcessState::running, "all good");
  b.set_session(1234);
  b.set_ownership_strength(7);
  b.record_step(1'000'000, 10);
  b.record_step(2'000'000, 30);
  b.record_step(4'000'000, 20);  // periods 1000, 2000 us

  hyq::msg::Status msg;
  b.fill(msg);
  EXPECT_EQ(msg.header().stamp_ns(), 4'000'000u);
  EXPECT_EQ(msg.header().session_id(), 1234u);
  EXPECT_EQ(msg.state(), hyq::msg::PROCESS_RUNNING);
  EXPECT_EQ(msg.detail().to_string(), "all good");
  EXPECT_EQ(msg.ownership_strength(), 7u);
  EXPECT_EQ(msg.loop_count(), 3u);
  EXPECT_DOUBLE_EQ(msg.loop_period_mean_us(), 1500.0);
  EXPECT_DOUBLE_EQ(msg.loop_period_max_us(), 2000.0);
  EXPECT_NEAR(msg.loop_jitter_std_us(), std::sqrt(2.0 * 500.0 * 500.0), 1e-9);  // sample std of {1000, 2000}
  EXPECT_DOUBLE_EQ(msg.exec_time_mean_us(), 20.0);
  EXPECT_DOUBLE_EQ(msg.exec_time_max_us(), 30.0);
  ASSERT_EQ(msg.counters().size(), 2u);
  EXPECT_EQ(msg.counters()[0].name().to_string(), "alpha");
  EXPECT_EQ(msg.counters()[0].value(), 2u);
  EXPECT_EQ(msg.counters()[1].name().to_string(), "zeta");
  EXPECT_EQ(msg.counters()[1].value(), 99u);
}

TEST(StatusBoard, SetStampWithoutAStep) {
  StatusBoard b;
  b.set_stamp(555);
  hyq::msg::Status msg;
  b.fill(msg);
  EXPECT_EQ(msg.header().stamp_ns(), 555u);
  EXPECT_EQ(msg.loop_count(), 0u);
}

TEST(StatusBoard, StateEnumMatchesTheMessageConstants) {
  StatusBoard b;
  hyq::msg::Status msg;
  const std::pair<ProcessState, std::uint8_t> pairs[] = {{ProcessState::starting, hyq::msg::PROCESS_STARTING},
                                                         {ProcessState::waiting, hyq::msg::PROCESS_WAITING},
                                                         {ProcessState::running, hyq::msg::PROCESS_RUNNING},
                                                         {ProcessState::degraded, hyq::msg::PROCESS_DEGRADED},
                                                         {ProcessState::stopping, hyq::msg::PROCESS_STOPPING}};
  for (const auto& [s, octet] : pairs) {
    b.set_state(s);
    b.fill(msg);
    EXPECT_EQ(msg.state(), octet) << hyq::runtime::to_string(s);
  }
}

TEST(StatusBoard, LongDetailIsTruncatedToFitTheMessage) {
  StatusBoard b;
  b.set_state(ProcessState::running, std::string(300, 'x'));
  hyq::msg::Status msg;
  b.fill(msg);
  const std::string d = msg.detail().to_string();
  EXPECT_LE(d.size(), 128u);  // string<128> in Status.idl
  EXPECT_GE(d.size(), 100u);
  EXPECT_EQ(d, std::string(d.size(), 'x'));
  b.set_state(ProcessState::running, "short");  // no leftovers from the long one
  b.fill(msg);
  EXPECT_EQ(msg.detail().to_string(), "short");
}

TEST(StatusBoard, AddCountersNamesEachFieldOfAStructInOrder) {
  StatusBoard b;
  struct Counters {
    StatusBoard::CounterId refused, repeated;
  };
  const auto c = b.add_counters<Counters>({"refused_steps", "repeated_references"});
  EXPECT_NE(c.refused, c.repeated);
  b.increment(c.repeated, 3);
  EXPECT_EQ(b.counter("repeated_references"), 3u);
  EXPECT_EQ(b.counter("refused_steps"), 0u);
}
