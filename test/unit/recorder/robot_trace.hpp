#pragma once
// Writes a trace as the recorder will: omgidl schemas from hyq_msgs, cdr
// payloads from the fastddsgen-generated types, log time = receive time,
// publish time = header stamp.
#include <string>

#include "cdr_test_payloads.hpp"
#include "hyq/mcap/writer.hpp"
#include "hyq/msgs/idl_schemas.hpp"

namespace hyq::test {

struct RobotTrace {
  static constexpr int kJointStates = 500;     // 1 kHz for 0.5 s
  static constexpr int kStatuses = 3;          // 2 Hz
  static constexpr int kMotionCommands = 125;  // 250 Hz
  static constexpr std::uint64_t kStart = 5'000'000'000ull;

  static std::uint64_t joint_state_time(int i) { return kStart + static_cast<std::uint64_t>(i) * 1'000'000; }

  static void write(const std::string& path, std::size_t chunk_size = 16 * 1024) {
    hyq::mcap::WriterOptions options;
    options.chunk_size = chunk_size;
    hyq::mcap::Writer writer(options);
    writer.open(path, "", "hyq_recorder test");
    auto schema = [&](const char* type) { return writer.add_schema(type, "omgidl", hyq::msgs::idl_schema(type)); };
    const auto js = writer.add_channel("hyq/robot/joint_state", "cdr", schema("hyq::msg::JointState"));
    const auto st = writer.add_channel("hyq/system/status", "cdr", schema("hyq::msg::Status"));
    const auto mc = writer.add_channel("hyq/motion/command", "cdr", schema("hyq::msg::MotionCommand"));
    writer.add_channel("hyq/sim/disturbance", "cdr", schema("hyq::msg::Disturbance"));  // no messages

    for (int i = 0; i < kJointStates; ++i) {
      const std::uint64_t t = joint_state_time(i);
      if (i % 4 == 0) {
        hyq::msg::MotionCommand m = make_motion_command();
        m.header().stamp_ns(t);
        m.header().seq(static_cast<std::uint64_t>(i / 4));
        const auto p = serialize_dds<hyq::msg::MotionCommandPubSubType>(m);
        writer.write(mc, static_cast<std::uint32_t>(i / 4), t + 200'000, t, p.data(), p.size());
      }
      if (i % 200 == 0) {
        hyq::msg::Status s = make_status(i / 200 + 1);
        s.header().stamp_ns(t);
        const auto p = serialize_dds<hyq::msg::StatusPubSubType>(s);
        writer.write(st, static_cast<std::uint32_t>(i / 200), t + 300'000, t, p.data(), p.size());
      }
      hyq::msg::JointState j = make_joint_state(i);
      j.header().stamp_ns(t);
      const auto p = serialize_dds<hyq::msg::JointStatePubSubType>(j);
      writer.write(js, static_cast<std::uint32_t>(i), t + 50'000, t, p.data(), p.size());
    }
    writer.close();
  }
};

}  // namespace hyq::test
