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

bool mayUseFifo(int priority) {
  if (geteuid() == 0) return true;
  rlimit rl{};
  return getrlimit(RLIMIT_RTPRIO, &rl) == 0 && rl.rlim_cur >= static_cast<rlim_t>(priority);
}

TEST(Launcher, ChildRunsAtTheRequestedRtPriority) {
  if (!mayUseFifo(10)) GTEST_SKIP() << "no privilege for SCHED_FIFO here";
  hyq::launcher::ProcessGroup group;
  hyq::launcher::ChildSpec spec;
  spec.name = "sleep";
  spec.executable = "/bin/sleep";
  spec.args = {"5"};
  spec.rt_priority = 10;
  const std::size_t i = group.start(spec);
  // the policy is set between fork and exec: wait until the child has exec'd
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  int policy = -1;
  while (std::chrono::steady_clock::now() < until) {
    policy = sched_getscheduler(group.pid(i));
    if (policy == SCHED_FIFO) break;
    usleep(1000);
  }
  sched_param sp{};
  ASSERT_EQ(sched_getparam(group.pid(i), &sp), 0);
  EXPECT_EQ(policy, SCHED_FIFO);
  EXPECT_EQ(sp.sched_priority, 10);
  group.kill(i);
}

TEST(Launcher, ChildRunsOnTheRequestedCpus) {
  hyq::launcher::ProcessGroup group;
  hyq::launcher::ChildSpec spec;
  spec.name = "sleep";
  spec.executable = "/bin/sleep";
  spec.args = {"5"};
  spec.cpus = {0};
  const std::size_t i = group.start(spec);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  cpu_set_t set;
  int count = -1;
  while (std::chrono::steady_clock::now() < until) {
    CPU_ZERO(&set);
    ASSERT_EQ(sched_getaffinity(group.pid(i), sizeof(set), &set), 0);
    count = CPU_COUNT(&set);
    if (count == 1) break;
    usleep(1000);
  }
  EXPECT_EQ(count, 1);
  EXPECT_TRUE(CPU_ISSET(0, &set));
  group.kill(i);
}

TEST(Launcher, ChildWithoutRtPriorityKeepsTheDefaultPolicy) {
  hyq::launcher::ProcessGroup group;
  hyq::launcher::ChildSpec spec;
  spec.name = "sleep";
  spec.executable = "/bin/sleep";
  spec.args = {"5"};
  const std::size_t i = group.start(spec);
  usleep(20000);
  EXPECT_EQ(sched_getscheduler(group.pid(i)), SCHED_OTHER);
  group.kill(i);
}

}  // namespace
