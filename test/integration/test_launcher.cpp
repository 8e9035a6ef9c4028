// The launcher's process start: the scheduling and CPUs it is asked for reach
// the child (realtime runs put the control path on SCHED_FIFO, on chosen CPUs).
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>

#include "hyq/launcher/process_group.hpp"

namespace {

// /bin/sleep 5: a child that stays long enough to be looked at
hyq::launcher::ChildSpec sleeper() {
  hyq::launcher::ChildSpec spec;
  spec.name = "sleep";
  spec.executable = "/bin/sleep";
  spec.args = {"5"};
  return spec;
}

// The child's scheduling is set between fork and exec: poll until `done`
// (at most 5 s).
template <typename Done>
void poll_until(Done done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!done() && std::chrono::steady_clock::now() < until) usleep(1000);
}

bool may_use_fifo(int priority) {
  if (geteuid() == 0) return true;
  rlimit rl{};
  return getrlimit(RLIMIT_RTPRIO, &rl) == 0 && rl.rlim_cur >= static_cast<rlim_t>(priority);
}

TEST(Launcher, ChildRunsAtTheRequestedRtPriority) {
  if (!may_use_fifo(10)) GTEST_SKIP() << "no privilege for SCHED_FIFO here";
  hyq::launcher::ProcessGroup group;
  hyq::launcher::ChildSpec spec = sleeper();
  spec.rt_priority = 10;
  const std::size_t i = group.start(spec);
  int policy = -1;
  poll_until([&] { return (policy = sched_getscheduler(group.pid(i))) == SCHED_FIFO; });
  sched_param sp{};
  ASSERT_EQ(sched_getparam(group.pid(i), &sp), 0);
  EXPECT_EQ(policy, SCHED_FIFO);
  EXPECT_EQ(sp.sched_priority, 10);
  group.kill(i);
}

TEST(Launcher, ChildRunsOnTheRequestedCpus) {
  hyq::launcher::ProcessGroup group;
  hyq::launcher::ChildSpec spec = sleeper();
  spec.cpus = {0};
  const std::size_t i = group.start(spec);
  cpu_set_t set;
  int count = -1;
  poll_until([&] {
    CPU_ZERO(&set);
    count = sched_getaffinity(group.pid(i), sizeof(set), &set) == 0 ? CPU_COUNT(&set) : -1;
    return count == 1;
  });
  EXPECT_EQ(count, 1);
  EXPECT_TRUE(CPU_ISSET(0, &set));
  group.kill(i);
}

TEST(Launcher, ChildWithoutRtPriorityKeepsTheDefaultPolicy) {
  hyq::launcher::ProcessGroup group;
  const std::size_t i = group.start(sleeper());
  usleep(20000);
  EXPECT_EQ(sched_getscheduler(group.pid(i)), SCHED_OTHER);
  group.kill(i);
}

}  // namespace
