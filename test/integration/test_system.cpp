// The system as separate processes over DDS on loopback: standing, the
// backend's watchdog when the joint impedance dies, a restarted impedance,
// and a stronger impedance taking over.
#include <hyq/msgs/GroundTruthPubSubTypes.h>
#include <hyq/msgs/ImpedanceReferencePubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/TorqueCommandPubSubTypes.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <mutex>
#include <string>
#include <vector>

#include "harness.hpp"

namespace {

using hyq::test::StatusWatch;
using hyq::test::System;
namespace topic = hyq::runtime::topic;
using namespace std::chrono_literals;

// Keeps the newest ground truth and joint state, and what the test needs of
// the torque-command stream (which writer, which stamps).
struct Watch {
  explicit Watch(hyq::runtime::Process& p)
      // deep histories: the test polls, and must see every sample
      : gt_reader(p.reader_for<hyq::msg::GroundTruthPubSubType>(topic::ground_truth)),
        js_reader(p.reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state, "record.reader")),
        cmd_reader(p.reader_for<hyq::msg::TorqueCommandPubSubType>(topic::torque_command, "record.reader")) {
    // taken as they arrive: a writer that goes away takes its unread
    // data-sharing samples with it
    cmd_reader.on_data([this] { take_commands(); });
  }
  ~Watch() { cmd_reader.stop_callbacks(); }

  // What the torque-command stream has shown so far.
  struct Commands {
    bool any = false;
    std::uint64_t last_stamp = 0, max_gap_ns = 0, writer_change_stamp = 0;
    int writer_changes = 0;
    eprosima::fastrtps::rtps::InstanceHandle_t last_writer;
    std::array<double, 12> last_tau{};
  };
  Commands commands() {
    std::lock_guard<std::mutex> lock(cmd_mutex);
    return commands_;
  }
  void reset_command_gap() {
    std::lock_guard<std::mutex> lock(cmd_mutex);
    commands_.max_gap_ns = 0;
  }

  // In the delivery thread. Each sample is taken before cmd_mutex is locked:
  // Fast DDS calls this holding the reader's own lock.
  void take_commands() {
    eprosima::fastdds::dds::SampleInfo info;
    while (cmd_reader.take(cmd, info)) {
      std::lock_guard<std::mutex> lock(cmd_mutex);
      Commands& c = commands_;
      const std::uint64_t s = cmd.header().stamp_ns();
      if (c.any && s > c.last_stamp) c.max_gap_ns = std::max(c.max_gap_ns, s - c.last_stamp);
      c.any = true;
      c.last_stamp = s;
      std::copy(cmd.tau().begin(), cmd.tau().end(), c.last_tau.begin());
      if (!(info.publication_handle == c.last_writer)) {
        ++c.writer_changes;
        c.last_writer = info.publication_handle;
        c.writer_change_stamp = s;
      }
    }
  }

  void poll() {
    while (gt_reader.take(gt)) have_gt = true;
    while (js_reader.take(js)) {
      have_js = true;
      if (js.mode() == hyq::msg::BACKEND_DAMPING && !first_damping_stamp && watch_damping)
        first_damping_stamp = js.header().stamp_ns();
      if (js.mode() == hyq::msg::BACKEND_TORQUE) last_torque_mode_stamp = js.header().stamp_ns();
    }
    // the commands are taken by the callback only
  }
  double trunk_height() {
    poll();
    return have_gt ? gt.base_position()[2] : 0.0;
  }
  std::uint64_t robot_time() {
    poll();
    return have_js ? js.header().stamp_ns() : 0;
  }

  hyq::runtime::Reader<hyq::msg::GroundTruthPubSubType> gt_reader;
  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader;
  hyq::runtime::Reader<hyq::msg::TorqueCommandPubSubType> cmd_reader;
  hyq::msg::GroundTruth gt;
  hyq::msg::JointState js;
  hyq::msg::TorqueCommand cmd;  // the delivery thread's
  bool have_gt = false, have_js = false;
  bool watch_damping = false;  // note the first damped state from now on
  std::uint64_t first_damping_stamp = 0, last_torque_mode_stamp = 0;

 private:
  std::mutex cmd_mutex;
  Commands commands_;
};

const double kStandingHeight = 0.5;  // m: the home posture stands at ~0.59

TEST(System, RobotStands) {
  System sys("stands");
  Watch w(sys.dds());
  sys.start("hyq_joint_impedance", "impedance");
  sys.start("hyq_sim", "sim", {"--lockstep", "--set", "stop_after_s=3"});
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() >= 2'900'000'000ull; }, 60s))
      << "robot time reached " << w.robot_time() * 1e-9 << " s";
  EXPECT_GT(w.trunk_height(), kStandingHeight);
  EXPECT_FALSE(w.gt.non_foot_contact());
  for (int f = 0; f < 4; ++f) EXPECT_TRUE(w.gt.foot_contact()[f]) << "foot " << f;
  for (std::size_t i = 0; i < sys.group().size(); ++i)
    EXPECT_EQ(sys.group().stop(i).code, 0) << sys.group().spec(i).name;
}

TEST(System, WatchdogDampsWhenTheImpedanceDiesAndARestartedOneResumes) {
  System sys("watchdog");
  Watch w(sys.dds());
  StatusWatch status(sys.dds());
  const auto imp = sys.start("hyq_joint_impedance", "impedance");
  // lockstep: what happens is a matter of robot time, whatever the load on the machine
  const auto sim = sys.start("hyq_sim", "sim", {"--lockstep"});
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() >= 2'000'000'000ull; }, 30s));
  ASSERT_GT(w.trunk_height(), kStandingHeight);
  w.poll();
  w.watch_damping = true;

  // Stopped from outside: it exits without handing over. (Not SIGKILL: Fast
  // DDS 2.9 can abort a peer that later waits on a shared-memory lock the
  // killed process held — "Interprocess mutex timeout when locking" — seen
  // once in CI; see docs/deployment.md, "Participant profiles".)
  sys.group().signal(imp, SIGTERM);
  ASSERT_TRUE(sys.group().wait(imp, 10s).exited);
  ASSERT_TRUE(System::wait_until(
      [&] {
        w.poll();
        return w.first_damping_stamp != 0;
      },
      10s))
      << "the simulator never reported damping";
  // The last command drives one period; damping must follow within 10 ms of
  // robot time without commands.
  const double gap_ms = (w.first_damping_stamp - w.commands().last_stamp) * 1e-6;
  EXPECT_LE(gap_ms, 11.0 + 1e-9) << "damping " << gap_ms << " ms after the last command";
  EXPECT_GE(gap_ms, 9.0) << "damping came before the watchdog's 10 ms";
  EXPECT_TRUE(System::wait_until([&] { return status.counter("sim", "watchdog_trips") >= 1; }, 5s));

  // A new impedance: the simulator, left running, resumes control.
  const std::uint64_t restart_time = w.robot_time();
  sys.start("hyq_joint_impedance", "impedance_2");
  ASSERT_TRUE(System::wait_until(
      [&] {
        w.poll();
        return w.last_torque_mode_stamp > restart_time;
      },
      20s))
      << "control did not resume";
  const std::uint64_t resumed = w.last_torque_mode_stamp;
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() > resumed + 3'000'000'000ull; }, 30s));
  EXPECT_GT(w.trunk_height(), kStandingHeight) << "the robot did not stand up again";
  EXPECT_TRUE(sys.group().running(sim)) << "the simulator must keep running";
  for (std::size_t i = 0; i < sys.group().size(); ++i)
    if (i != imp) {
      EXPECT_EQ(sys.group().stop(i).code, 0) << sys.group().spec(i).name;
    }
}

TEST(System, StrongerImpedanceTakesOverWithoutAGap) {
  System sys("takeover");
  Watch w(sys.dds());
  StatusWatch status(sys.dds());
  const auto weak = sys.start("hyq_joint_impedance", "impedance_weak", {"--strength", "10"});
  sys.start("hyq_sim", "sim", {"--lockstep", "--set", "lockstep.timeout_s=0.05"});
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() >= 1'500'000'000ull; }, 30s));
  const int changes_before = w.commands().writer_changes;
  w.reset_command_gap();
  const std::uint64_t missed_before = status.counter("sim", "torque_commands_missed");

  sys.start("hyq_joint_impedance", "impedance_strong", {"--strength", "20"});
  ASSERT_TRUE(System::wait_until(
      [&] {
        w.poll();
        return w.commands().writer_changes > changes_before;
      },
      20s))
      << "the stronger impedance never took over";
  const std::uint64_t takeover = w.commands().writer_change_stamp;
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() > takeover + 1'000'000'000ull; }, 10s));
  const std::uint64_t gap_ns = w.commands().max_gap_ns;
  EXPECT_LE(gap_ns, 5'000'000u) << "gap of " << gap_ns * 1e-6 << " ms in the commands";

  // The weak one can go; the strong one keeps the robot standing.
  EXPECT_EQ(sys.group().stop(weak).code, 0);
  const std::uint64_t stopped = w.robot_time();
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() > stopped + 2'000'000'000ull; }, 10s));
  const std::uint64_t gap_after_ns = w.commands().max_gap_ns;
  EXPECT_LE(gap_after_ns, 5'000'000u) << "gap of " << gap_after_ns * 1e-6 << " ms after the weak one stopped";
  EXPECT_GT(w.trunk_height(), kStandingHeight);
  EXPECT_EQ(status.counter("sim", "watchdog_trips"), 0u);
  // A step whose command was late went on with the previous one: the sim's
  // longest stretch without a fresh command, in robot time.
  EXPECT_LE(status.counter("sim", "longest_command_gap_ns"), 5'000'000u)
      << "missed steps: " << status.counter("sim", "torque_commands_missed") - missed_before;
  for (std::size_t i = 0; i < sys.group().size(); ++i)
    if (i != weak) {
      EXPECT_EQ(sys.group().stop(i).code, 0) << sys.group().spec(i).name;
    }
}

TEST(System, NonFiniteReferencesAreRejectedAndCounted) {
  System sys("nan");
  Watch w(sys.dds());
  StatusWatch status(sys.dds());
  sys.start("hyq_joint_impedance", "impedance");
  sys.start("hyq_sim", "sim", {"--realtime"});
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() >= 1'000'000'000ull; }, 30s));
  auto writer = sys.dds().make_writer<hyq::msg::ImpedanceReferencePubSubType>(topic::impedance_reference);
  ASSERT_TRUE(System::wait_until([&] { return writer.matched() >= 1; }, 10s));
  hyq::msg::ImpedanceReference ref;
  for (int i = 0; i < 12; ++i) {
    ref.q_des()[i] = w.js.q()[i];
    ref.kp()[i] = 300;
    ref.kd()[i] = 10;
  }
  ref.q_des()[4] = std::nan("");
  ref.tau_ff()[7] = INFINITY;
  const int n = 20;
  for (int k = 0; k < n; ++k) {
    ref.header().stamp_ns(w.robot_time());
    ref.header().session_id(w.js.header().session_id());
    writer.write(ref);
    std::this_thread::sleep_for(5ms);
  }
  // best effort: the first sample may race the reader's match; none may pass
  EXPECT_TRUE(System::wait_until([&] { return status.counter("impedance", "rejected_nan") >= n - 2; }, 5s))
      << "rejected: " << status.counter("impedance", "rejected_nan");
  EXPECT_EQ(status.counter("impedance", "references"), 0u);
  w.poll();
  const auto commands = w.commands();
  EXPECT_TRUE(commands.any);
  for (double tau : commands.last_tau) EXPECT_TRUE(std::isfinite(tau));
  const std::uint64_t t = w.robot_time();
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() > t + 500'000'000ull; }, 10s));
  EXPECT_GT(w.trunk_height(), kStandingHeight);
}

// A hot standby (a second impedance of lower strength, answering the same
// states) must not disturb the primary: Fast DDS 2.9's KEEP_LAST history
// evicts the oldest sample of any writer before it applies ownership, so a
// reader of depth 1 lost the owner's commands to the standby's (the robot
// fell). Then the primary stops and the standby takes over at once.
class Standby : public ::testing::TestWithParam<bool> {};

TEST_P(Standby, AWeakerImpedanceNeverDisturbsThePrimaryAndTakesOverWhenItStops) {
  const bool lockstep = GetParam();
  System sys(lockstep ? "standby-lockstep" : "standby-realtime");
  Watch w(sys.dds());
  StatusWatch status(sys.dds());
  const auto primary = sys.start("hyq_joint_impedance", "impedance_primary", {"--strength", "20"});
  sys.start("hyq_sim", "sim",
            lockstep ? std::vector<std::string>{"--lockstep", "--set", "lockstep.timeout_s=0.05"}
                     : std::vector<std::string>{"--realtime"});
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() >= 1'000'000'000ull; }, 30s));
  // The primary alone for 2 s first: in real time, the machine's own share
  // of late answers (a busy or noisy host misses some without any standby).
  const std::uint64_t ta = w.robot_time();
  ASSERT_TRUE(status.wait_fresh("sim", ta, 10s));
  const auto alone_steps_before = status.counter("sim", "sim_steps");
  const auto alone_missed_before = status.counter("sim", "torque_commands_missed");
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() > ta + 2'000'000'000ull; }, 60s));
  ASSERT_TRUE(status.wait_fresh("sim", ta + 2'000'000'000ull, 10s));
  const double alone_missed_share =
      static_cast<double>(status.counter("sim", "torque_commands_missed") - alone_missed_before) /
      static_cast<double>(std::max<std::uint64_t>(1, status.counter("sim", "sim_steps") - alone_steps_before));
  sys.start("hyq_joint_impedance", "impedance_standby", {"--strength", "10"});
  ASSERT_TRUE(System::wait_until([&] { return status.counter("impedance_standby", "steps") >= 200; }, 20s))
      << "the standby never answered";
  const auto steps_before = status.counter("sim", "sim_steps");
  const auto missed_before = status.counter("sim", "torque_commands_missed");
  const auto trips_before = status.counter("sim", "watchdog_trips");
  const int changes_before = w.commands().writer_changes;
  const std::uint64_t t0 = w.robot_time();
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() > t0 + 3'000'000'000ull; }, 60s));
  ASSERT_TRUE(status.wait_fresh("sim", t0 + 3'000'000'000ull, 10s));
  const auto steps = status.counter("sim", "sim_steps") - steps_before;
  const auto missed = status.counter("sim", "torque_commands_missed") - missed_before;
  EXPECT_GT(steps, 2500u);
  EXPECT_EQ(w.commands().writer_changes, changes_before) << "the standby took over from a live primary";
  if (lockstep) {
    EXPECT_EQ(missed, 0u);
    EXPECT_EQ(status.counter("sim", "watchdog_trips"), trips_before) << "the standby cut the primary off";
  } else {
    // Late answers come with a noisy host (28 % of the steps with the
    // primary alone, on a bad day); lost ones came on top: the fault this
    // guards against left 64 % of the steps without their command on a quiet
    // host. A weak check in real time: the lockstep variant is the exact one.
    const double share = static_cast<double>(missed) / static_cast<double>(steps);
    EXPECT_LT(share, std::min(0.6, alone_missed_share + 0.25))
        << missed << " of " << steps << " steps without their command; alone " << alone_missed_share;
  }
  EXPECT_GT(w.trunk_height(), kStandingHeight);

  // The primary stops: the standby's commands become the robot's, and it
  // stands. Not yet within the 5 ms a takeover should take: the stopping
  // primary keeps its ownership until its participant goes (up to 0.7 s of
  // robot time measured), so this bounds only that the robot is held.
  w.reset_command_gap();
  EXPECT_EQ(sys.group().stop(primary).code, 0);
  const std::uint64_t stopped = w.robot_time();
  ASSERT_TRUE(System::wait_until([&] { return w.robot_time() > stopped + 2'000'000'000ull; }, 30s));
  EXPECT_EQ(w.commands().writer_changes, changes_before + 1) << "the standby never took over";
  const std::uint64_t gap_ns = w.commands().max_gap_ns;
  EXPECT_LE(gap_ns, 1'000'000'000u) << "gap of " << gap_ns * 1e-6 << " ms at the takeover";
  EXPECT_GT(w.trunk_height(), kStandingHeight);
  for (std::size_t i = 0; i < sys.group().size(); ++i)
    if (i != primary) {
      EXPECT_EQ(sys.group().stop(i).code, 0) << sys.group().spec(i).name;
    }
}

INSTANTIATE_TEST_SUITE_P(System, Standby, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Lockstep" : "Realtime"; });

}  // namespace

// A backend swap (docs/architecture.md, "Swapping"): the estimator sees the new
// session id, re-initialises and converges again on the new robot, while it
// keeps running. The backends run in real time and until stopped, as a robot
// does: a lockstep run of a fixed length paced by the impedance alone can end
// before the estimator has discovered it (seen under load in CI: sim_2's 2 s
// ran in 0.43 s of wall time, and the estimator matched it 0.06 s after).
TEST(System, EstimatorReinitialisesWhenTheBackendIsSwapped) {
  System sys("estimator_swap");
  StatusWatch status(sys.dds());
  const auto est = sys.start("hyq_estimator", "estimator");
  sys.start("hyq_joint_impedance", "impedance");
  const auto sim1 = sys.start("hyq_sim", "sim", {"--realtime"});
  ASSERT_TRUE(System::wait_until([&] { return status.counter("estimator", "converged") >= 1; }, 60s))
      << "the estimator never converged on the first backend";
  EXPECT_EQ(status.counter("estimator", "session_changes"), 0u);
  sys.group().signal(sim1, SIGTERM);
  ASSERT_TRUE(sys.group().wait(sim1, 10s).exited);
  sys.start("hyq_sim", "sim_2", {"--realtime", "--seed", "7"});
  ASSERT_TRUE(System::wait_until([&] { return status.counter("estimator", "session_changes") >= 1; }, 60s))
      << "the estimator did not notice the new backend";
  EXPECT_TRUE(System::wait_until([&] { return status.counter("estimator", "converged") >= 2; }, 60s))
      << "the estimator did not converge again";
  EXPECT_EQ(status.counter("estimator", "rejected_input"), 0u);
  EXPECT_TRUE(sys.group().running(est));
  for (std::size_t i = 0; i < sys.group().size(); ++i)
    if (sys.group().running(i)) {
      EXPECT_EQ(sys.group().stop(i).code, 0) << sys.group().spec(i).name;
    }
}
