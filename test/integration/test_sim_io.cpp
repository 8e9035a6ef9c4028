// The simulator's inputs and outputs over DDS: a disturbance on the trunk,
// sensor noise and bias, pause and reset.
#include <hyq/msgs/DisturbancePubSubTypes.h>
#include <hyq/msgs/GroundTruthPubSubTypes.h>
#include <hyq/msgs/ImuPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/SimControlPubSubTypes.h>

#include <cmath>
#include <vector>

#include "harness.hpp"

namespace {

using hyq::test::System;
namespace topic = hyq::runtime::topic;
using namespace std::chrono_literals;

// HyQ released high above the ground: in free fall nothing but gravity and
// what the test applies acts on it (no controller: the watchdog damps the joints).
const std::vector<std::string> kHighUp = {"--realtime", "--set", "initial_posture.base_position=[0, 0, 20]"};

TEST(SimIo, DisturbanceOnTheTrunkChangesTheMomentumByItsImpulse) {
  System sys("disturbance");
  hyq::runtime::Reader<hyq::msg::GroundTruthPubSubType> gt_reader{
      sys.dds().reader_for<hyq::msg::GroundTruthPubSubType>(topic::ground_truth, "reader")};
  auto writer = sys.dds().make_writer<hyq::msg::DisturbancePubSubType>(topic::disturbance);
  sys.start("hyq_sim", "sim", kHighUp);
  hyq::msg::GroundTruth gt;
  ASSERT_TRUE(
      System::wait_until([&] { return gt_reader.take_latest(gt) && gt.header().stamp_ns() > 100'000'000; }, 20s));
  ASSERT_TRUE(System::wait_until([&] { return writer.matched() >= 1; }, 10s));
  const std::uint64_t start = gt.header().stamp_ns() + 200'000'000;  // 0.2 s ahead
  const double mass = 84.756, force = 100.0, duration = 0.2;
  hyq::msg::Disturbance d;
  d.body("trunk");
  d.force() = {0.0, force, 0.0};
  d.start_ns(start);
  d.duration_ns(static_cast<std::uint64_t>(duration * 1e9));
  writer.write(d);
  double vy_before = NAN, vy_after = NAN;
  ASSERT_TRUE(System::wait_until(
      [&] {
        while (gt_reader.take(gt)) {
          const std::uint64_t t = gt.header().stamp_ns();
          if (t <= start) vy_before = gt.com_velocity()[1];
          if (t >= start + static_cast<std::uint64_t>(duration * 1e9) + 50'000'000) {
            vy_after = gt.com_velocity()[1];
            return true;
          }
        }
        return false;
      },
      20s));
  ASSERT_TRUE(std::isfinite(vy_before));
  EXPECT_NEAR(vy_after - vy_before, force * duration / mass, 0.02 * force * duration / mass);
}

TEST(SimIo, SensorNoiseAndBiasAreAsConfigured) {
  System sys("noise");
  hyq::runtime::Reader<hyq::msg::ImuPubSubType> imu_reader{
      sys.dds().reader_for<hyq::msg::ImuPubSubType>(topic::imu, "record.reader")};
  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader{
      sys.dds().reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state, "record.reader")};
  std::vector<std::string> args = kHighUp;
  args.insert(args.end(), {"--set",
                           "noise={enabled: true, gyro_std: 0.002, gyro_bias: [0.01, -0.02, 0.0], "
                           "encoder_q_std: 0.001, accel_std: 0.0, accel_bias: [0, 0, 0]}",
                           "--seed", "3"});
  sys.start("hyq_sim", "sim", args);
  std::vector<double> gx, gy, q0;
  hyq::msg::Imu imu;
  hyq::msg::JointState js;
  ASSERT_TRUE(System::wait_until(
      [&] {
        while (imu_reader.take(imu))
          if (imu.header().stamp_ns() > 50'000'000) {
            gx.push_back(imu.angular_velocity()[0]);
            gy.push_back(imu.angular_velocity()[1]);
          }
        while (js_reader.take(js))
          if (js.header().stamp_ns() > 50'000'000) q0.push_back(js.q()[0]);
        return gx.size() >= 400 && q0.size() >= 400;
      },
      20s));
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / v.size();
  };
  auto stdev = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  };
  // in free fall the trunk does not turn and the joints barely move
  EXPECT_NEAR(mean(gx), 0.01, 0.0005);
  EXPECT_NEAR(mean(gy), -0.02, 0.0005);
  EXPECT_NEAR(stdev(gx), 0.002, 0.0003);
  EXPECT_NEAR(stdev(q0), 0.001, 0.00015);
}

TEST(SimIo, PauseStopsRobotTimeAndResetRestoresThePosture) {
  System sys("pause");
  hyq::runtime::Reader<hyq::msg::GroundTruthPubSubType> gt_reader{
      sys.dds().reader_for<hyq::msg::GroundTruthPubSubType>(topic::ground_truth, "reader")};
  auto ctl = sys.dds().make_writer<hyq::msg::SimControlPubSubType>(topic::sim_control);
  sys.start("hyq_sim", "sim", kHighUp);
  hyq::msg::GroundTruth gt;
  ASSERT_TRUE(
      System::wait_until([&] { return gt_reader.take_latest(gt) && gt.header().stamp_ns() > 300'000'000; }, 20s));
  ASSERT_TRUE(System::wait_until([&] { return ctl.matched() >= 1; }, 10s));
  hyq::msg::SimControl c;
  c.command(hyq::msg::SIM_PAUSE);
  ctl.write(c);
  // paused: no new state for 300 ms of wall time (on a loaded machine the
  // states already under way may take a while to come)
  std::uint64_t paused_at = 0;
  ASSERT_TRUE(System::wait_until(
      [&] {
        std::this_thread::sleep_for(300ms);
        const bool moved = gt_reader.take_latest(gt);
        paused_at = gt.header().stamp_ns();
        return !moved;
      },
      10s))
      << "robot time went on while paused";
  const double z_fallen = gt.base_position()[2];
  EXPECT_LT(z_fallen, 19.9);

  c.command(hyq::msg::SIM_RESET);
  c.has_posture(true);
  c.base_position() = {1.0, 2.0, 10.0};
  c.base_orientation() = {1.0, 0.0, 0.0, 0.0};
  const double home[12] = {-0.2, 0.75, -1.5, -0.2, 0.75, -1.5, -0.2, -0.75, 1.5, -0.2, -0.75, 1.5};
  for (int i = 0; i < 12; ++i) c.q()[i] = home[i];
  ctl.write(c);
  c.command(hyq::msg::SIM_RESUME);
  ctl.write(c);
  ASSERT_TRUE(System::wait_until([&] { return gt_reader.take(gt) && gt.header().stamp_ns() > paused_at; }, 10s));
  EXPECT_NEAR(gt.base_position()[0], 1.0, 0.01);
  EXPECT_NEAR(gt.base_position()[1], 2.0, 0.01);
  EXPECT_NEAR(gt.base_position()[2], 10.0, 0.05);
}

}  // namespace
