#pragma once
// Payloads serialised by the real fastddsgen-generated topic types (target
// hyq_msgs), with every field set to a distinct value, for the CDR decoder
// and CSV tests.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>
#include <hyq/msgs/StatusPubSubTypes.h>

namespace hyq::test {

// Through the TopicDataType, exactly as a DDS writer produces the payload
// (encapsulation CDR_LE on this machine).
template <class PubSubType, class Message>
std::vector<std::uint8_t> serialize_dds(Message msg) {  // a copy: serialize() takes void*
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

// With Fast CDR directly, in the given byte order (to cover big endian).
template <class Message>
std::vector<std::uint8_t> serialize_cdr(const Message& msg, eprosima::fastcdr::Cdr::Endianness endianness,
                                        std::size_t max_size) {
  std::vector<char> buffer(max_size);
  eprosima::fastcdr::FastBuffer fast_buffer(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast_buffer, endianness, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  msg.serialize(cdr);
  const auto* p = reinterpret_cast<const std::uint8_t*>(buffer.data());
  return std::vector<std::uint8_t>(p, p + cdr.getSerializedDataLength());
}

// Doubles that exercise every bit: fractions, negatives, -0, a denormal,
// the extremes.
inline double test_double(int i) {
  switch (i % 7) {
    case 0:
      return -0.0;
    case 1:
      return std::numeric_limits<double>::denorm_min() * (i + 1);
    case 2:
      return std::numeric_limits<double>::max() / (i + 1);
    case 3:
      return -std::numeric_limits<double>::min() * (i + 1);
    default:
      return std::sin(i + 0.1) * std::pow(10.0, i % 5) + 1.0 / 3.0;
  }
}

inline void fill_header(hyq::msg::MessageHeader& h, std::uint64_t base) {
  h.stamp_ns(base + 123456789012345678ull);
  h.seq(base + 42);
  h.session_id(0xFEDCBA9876543210ull - base);
}

inline hyq::msg::JointState make_joint_state(int k = 0) {
  hyq::msg::JointState msg;
  fill_header(msg.header(), static_cast<std::uint64_t>(k));
  for (int i = 0; i < 12; ++i) {
    msg.q()[i] = test_double(i + k);
    msg.qd()[i] = test_double(100 + i + k);
    msg.tau()[i] = test_double(200 + i + k);
  }
  return msg;
}

inline hyq::msg::Status make_status(int counters = 3) {
  hyq::msg::Status msg;
  fill_header(msg.header(), 7);
  msg.name("recorder-1");
  msg.host("hyq-pc, \"lab\"");  // a comma and quotes, for the CSV
  msg.pid(4242);
  msg.ownership_strength(7);
  msg.state(hyq::msg::PROCESS_DEGRADED);
  msg.detail("watchdog: no torque command for 12 ms\nholding");
  msg.wall_time_ns(1734567890123456789ull);
  msg.loop_count(987654321);
  msg.loop_period_mean_us(1000.0625);
  msg.loop_period_max_us(test_double(5));
  msg.loop_jitter_std_us(test_double(6));
  msg.exec_time_mean_us(test_double(8));
  msg.exec_time_max_us(-1.0 / 7.0);
  for (int i = 0; i < counters; ++i) {
    hyq::msg::Counter c;
    c.name(i == 0 ? "rejected_stale" : (i == 1 ? "" : "x"));
    c.value((std::uint64_t{1} << ((20 * i) % 64)) + static_cast<std::uint64_t>(i));
    msg.counters().push_back(c);
  }
  return msg;
}

inline hyq::msg::MotionCommand make_motion_command() {
  hyq::msg::MotionCommand msg;
  fill_header(msg.header(), 3);
  msg.mode(hyq::msg::MOTION_TOUCH_DOWN_23);
  msg.stance_pair(hyq::msg::STANCE_RF_LH);
  msg.y_h_preview_dt(0.004);
  msg.y_h_preview_len(97);
  for (int i = 0; i < 128; ++i) msg.y_h_preview()[i] = test_double(300 + i);
  for (int i = 0; i < 10; ++i) {
    msg.y_m_ref()[i] = test_double(500 + i);
    msg.yd_m_ref()[i] = test_double(520 + i);
    msg.ydd_m_ff()[i] = test_double(540 + i);
  }
  return msg;
}

}  // namespace hyq::test
