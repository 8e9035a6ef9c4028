// hyq::idl::decode_cdr against payloads serialised by the real
// fastddsgen-generated types and by Fast CDR directly, both byte orders.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#include "cdr_test_payloads.hpp"
#include "hyq/idl/cdr.hpp"
#include "hyq/idl/idl.hpp"
#include "hyq/msgs/idl_schemas.hpp"

namespace {

using eprosima::fastcdr::Cdr;
using hyq::idl::CdrError;
using hyq::idl::decode_cdr;
using hyq::idl::parse_idl;
using hyq::idl::Primitive;
using hyq::idl::Value;
using ::testing::HasSubstr;

// Bit-exact double comparison (-0.0 differs from 0.0).
::testing::AssertionResult same_bits(double actual, double expected) {
  if (std::memcmp(&actual, &expected, sizeof(double)) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " != " << expected;
}

struct Decoded {
  hyq::idl::IdlSchema schema;
  Value value;
};

Decoded decode(const char* type_name, const std::vector<std::uint8_t>& payload) {
  Decoded d{parse_idl(hyq::msgs::idl_schema(type_name)), Value()};
  d.value = decode_cdr(*d.schema.find_struct(type_name), payload.data(), payload.size());
  return d;
}

// Mode-like members are enums or octets (the project uses both forms).
std::int64_t integer_of(const Value& v) { return v.kind() == Value::Kind::kEnum ? v.enum_value() : v.as_int(); }
void expect_enumerator(const Value& v, std::int64_t value, const char* name) {
  EXPECT_EQ(integer_of(v), value);
  if (v.kind() == Value::Kind::kEnum) {
    EXPECT_EQ(v.enum_name(), name);
  }
}

void expect_header(const Value& h, const hyq::msg::MessageHeader& expected) {
  EXPECT_EQ(h["stamp_ns"].as_uint(), expected.stamp_ns());
  EXPECT_EQ(h["seq"].as_uint(), expected.seq());
  EXPECT_EQ(h["session_id"].as_uint(), expected.session_id());
  EXPECT_EQ(h["session_id"].primitive(), Primitive::kUInt64);
}

void expect_joint_state(const Value& v, const hyq::msg::JointState& msg) {
  expect_header(v["header"], msg.header());
  ASSERT_EQ(v["q"].size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_TRUE(same_bits(v["q"][i].as_double(), msg.q()[i])) << "q[" << i << "]";
    EXPECT_TRUE(same_bits(v["qd"][i].as_double(), msg.qd()[i])) << "qd[" << i << "]";
    EXPECT_TRUE(same_bits(v["tau"][i].as_double(), msg.tau()[i])) << "tau[" << i << "]";
  }
}

void expect_status(const Value& v, const hyq::msg::Status& msg) {
  expect_header(v["header"], msg.header());
  EXPECT_EQ(v["name"].as_string(), msg.name().c_str());
  EXPECT_EQ(v["host"].as_string(), msg.host().c_str());
  EXPECT_EQ(v["pid"].as_uint(), msg.pid());
  EXPECT_EQ(v["ownership_strength"].as_uint(), msg.ownership_strength());
  expect_enumerator(v["state"], static_cast<std::int64_t>(msg.state()), "PROCESS_DEGRADED");
  EXPECT_EQ(v["detail"].as_string(), msg.detail().c_str());
  EXPECT_EQ(v["wall_time_ns"].as_uint(), msg.wall_time_ns());
  EXPECT_EQ(v["loop_count"].as_uint(), msg.loop_count());
  EXPECT_TRUE(same_bits(v["loop_period_mean_us"].as_double(), msg.loop_period_mean_us()));
  EXPECT_TRUE(same_bits(v["loop_period_max_us"].as_double(), msg.loop_period_max_us()));
  EXPECT_TRUE(same_bits(v["loop_jitter_std_us"].as_double(), msg.loop_jitter_std_us()));
  EXPECT_TRUE(same_bits(v["exec_time_mean_us"].as_double(), msg.exec_time_mean_us()));
  EXPECT_TRUE(same_bits(v["exec_time_max_us"].as_double(), msg.exec_time_max_us()));
  ASSERT_EQ(v["counters"].size(), msg.counters().size());
  for (std::size_t i = 0; i < msg.counters().size(); ++i) {
    EXPECT_EQ(v["counters"][i]["name"].as_string(), msg.counters()[i].name().c_str()) << i;
    EXPECT_EQ(v["counters"][i]["value"].as_uint(), msg.counters()[i].value()) << i;
  }
}

TEST(CdrDecoder, JointStateFromDdsSerializer) {
  for (int k = 0; k < 7; ++k) {
    const hyq::msg::JointState msg = hyq::test::make_joint_state(k);
    const auto payload = hyq::test::serialize_dds<hyq::msg::JointStatePubSubType>(msg);
    ASSERT_EQ(payload[0], 0x00);
    ASSERT_EQ(payload[1], 0x01) << "CDR_LE";
    const Decoded d = decode("hyq::msg::JointState", payload);
    expect_joint_state(d.value, msg);
  }
}

TEST(CdrDecoder, StatusFromDdsSerializer) {
  for (const int counters : {0, 1, 3, 16}) {
    SCOPED_TRACE(counters);
    const hyq::msg::Status msg = hyq::test::make_status(counters);
    const Decoded d = decode("hyq::msg::Status", hyq::test::serialize_dds<hyq::msg::StatusPubSubType>(msg));
    expect_status(d.value, msg);
  }
}

TEST(CdrDecoder, MotionCommandFromDdsSerializer) {
  const hyq::msg::MotionCommand msg = hyq::test::make_motion_command();
  const Decoded d = decode("hyq::msg::MotionCommand", hyq::test::serialize_dds<hyq::msg::MotionCommandPubSubType>(msg));
  const Value& v = d.value;
  expect_header(v["header"], msg.header());
  expect_enumerator(v["mode"], static_cast<std::int64_t>(hyq::msg::MOTION_TOUCH_DOWN_23), "MOTION_TOUCH_DOWN_23");
  expect_enumerator(v["stance_pair"], static_cast<std::int64_t>(hyq::msg::STANCE_RF_LH), "STANCE_RF_LH");
  EXPECT_TRUE(same_bits(v["y_h_preview_dt"].as_double(), 0.004));
  EXPECT_EQ(v["y_h_preview_len"].as_uint(), 97u);
  EXPECT_EQ(v["y_h_preview_len"].primitive(), Primitive::kUInt16);
  ASSERT_EQ(v["y_h_preview"].size(), 128u);
  for (std::size_t i = 0; i < 128; ++i)
    EXPECT_TRUE(same_bits(v["y_h_preview"][i].as_double(), msg.y_h_preview()[i])) << i;
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_TRUE(same_bits(v["y_m_ref"][i].as_double(), msg.y_m_ref()[i])) << i;
    EXPECT_TRUE(same_bits(v["yd_m_ref"][i].as_double(), msg.yd_m_ref()[i])) << i;
    EXPECT_TRUE(same_bits(v["ydd_m_ff"][i].as_double(), msg.ydd_m_ff()[i])) << i;
  }
}

TEST(CdrDecoder, BigEndianPayloads) {
  const hyq::msg::Status status = hyq::test::make_status(5);
  const auto be = hyq::test::serialize_cdr(status, Cdr::BIG_ENDIANNESS, hyq::msg::StatusPubSubType().m_typeSize);
  ASSERT_EQ(be[1], 0x00) << "CDR_BE";
  expect_status(decode("hyq::msg::Status", be).value, status);

  const hyq::msg::JointState js = hyq::test::make_joint_state(2);
  const auto be_js = hyq::test::serialize_cdr(js, Cdr::BIG_ENDIANNESS, hyq::msg::JointStatePubSubType().m_typeSize);
  expect_joint_state(decode("hyq::msg::JointState", be_js).value, js);
}

// Every primitive after a 1-byte one (alignment), nested and multi-dim
// arrays, sequences of structs, strings: written field by field with Fast
// CDR, in both byte orders.
const char* const kAllTypes = R"(
  module t {
    enum E { E0, E1, E2 };
    struct Inner { char c; double d; };
    struct All {
      boolean b; double d0; octet o; unsigned long long ull; char c; long long ll;
      int8 i8; short s; unsigned short us; long l; unsigned long ul; float f; double d;
      string str; E e; short grid[2][3]; sequence<Inner> inners; sequence<long, 4> bounded;
      Inner in; string<5> empty; boolean flags[3]; uint8 last;
    };
  };)";

std::vector<std::uint8_t> serialize_all(Cdr::Endianness endianness, std::uint32_t bounded_count = 2) {
  std::vector<char> buffer(1024);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  Cdr cdr(fb, endianness, Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  cdr << true << 2.5 << std::uint8_t{200} << std::uint64_t{18000000000000000000ull} << 'x' << std::int64_t{-5}
      << std::int8_t{-100} << std::int16_t{-300} << std::uint16_t{60000} << std::int32_t{-70000}
      << std::uint32_t{4000000000u} << 1.5f << -1e300 << std::string("hello, world") << std::uint32_t{2};
  for (std::int16_t g = 0; g < 6; ++g) cdr << static_cast<std::int16_t>(g * 11 - 20);
  cdr << std::uint32_t{2} << 'p' << 0.25 << 'q' << -0.5;
  cdr << bounded_count;
  for (std::uint32_t i = 0; i < bounded_count; ++i) cdr << static_cast<std::int32_t>(i * 1000 + 7);
  cdr << 'r' << 3.75 << std::string("") << true << false << true << std::uint8_t{9};
  const auto* p = reinterpret_cast<const std::uint8_t*>(buffer.data());
  return std::vector<std::uint8_t>(p, p + cdr.getSerializedDataLength());
}

TEST(CdrDecoder, AllTypesBothByteOrders) {
  const auto schema = parse_idl(kAllTypes);
  const auto& all = *schema.find_struct("t::All");
  for (const auto endianness : {Cdr::LITTLE_ENDIANNESS, Cdr::BIG_ENDIANNESS}) {
    SCOPED_TRACE(endianness == Cdr::BIG_ENDIANNESS ? "big endian" : "little endian");
    const auto payload = serialize_all(endianness);
    const Value v = decode_cdr(all, payload.data(), payload.size());
    EXPECT_TRUE(v["b"].as_bool());
    EXPECT_EQ(v["d0"].as_double(), 2.5);
    EXPECT_EQ(v["o"].as_uint(), 200u);
    EXPECT_EQ(v["ull"].as_uint(), 18000000000000000000ull);
    EXPECT_EQ(v["c"].as_int(), 'x');
    EXPECT_EQ(v["c"].primitive(), Primitive::kChar);
    EXPECT_EQ(v["ll"].as_int(), -5);
    EXPECT_EQ(v["i8"].as_int(), -100);
    EXPECT_EQ(v["s"].as_int(), -300);
    EXPECT_EQ(v["us"].as_uint(), 60000u);
    EXPECT_EQ(v["l"].as_int(), -70000);
    EXPECT_EQ(v["ul"].as_uint(), 4000000000u);
    EXPECT_EQ(v["f"].as_double(), 1.5);
    EXPECT_EQ(v["f"].primitive(), Primitive::kFloat32);
    EXPECT_EQ(v["d"].as_double(), -1e300);
    EXPECT_EQ(v["str"].as_string(), "hello, world");
    EXPECT_EQ(v["e"].enum_name(), "E2");
    ASSERT_EQ(v["grid"].size(), 2u);
    ASSERT_EQ(v["grid"][1].size(), 3u);
    EXPECT_EQ(v["grid"][0][0].as_int(), -20);
    EXPECT_EQ(v["grid"][1][2].as_int(), 35);
    ASSERT_EQ(v["inners"].size(), 2u);
    EXPECT_EQ(v["inners"][0]["c"].as_int(), 'p');
    EXPECT_EQ(v["inners"][1]["d"].as_double(), -0.5);
    ASSERT_EQ(v["bounded"].size(), 2u);
    EXPECT_EQ(v["bounded"][1].as_int(), 1007);
    EXPECT_EQ(v["in"]["d"].as_double(), 3.75);
    EXPECT_EQ(v["empty"].as_string(), "");
    EXPECT_TRUE(v["flags"][0].as_bool());
    EXPECT_FALSE(v["flags"][1].as_bool());
    EXPECT_EQ(v["last"].as_uint(), 9u);
  }
}

std::string error_of(const hyq::idl::StructDef& root, const std::vector<std::uint8_t>& payload) {
  try {
    decode_cdr(root, payload.data(), payload.size());
  } catch (const CdrError& e) {
    return e.what();
  }
  return "";
}

TEST(CdrDecoder, MalformedPayloads) {
  const auto schema = parse_idl(hyq::msgs::idl_schema("hyq::msg::JointState"));
  const auto& root = *schema.find_struct("hyq::msg::JointState");
  auto payload = hyq::test::serialize_dds<hyq::msg::JointStatePubSubType>(hyq::test::make_joint_state());

  auto cut = payload;
  cut.resize(cut.size() - 3);
  EXPECT_THAT(error_of(root, cut), HasSubstr("truncated payload at byte"));
  EXPECT_THAT(error_of(root, cut), HasSubstr("(member tau[11])"));
  EXPECT_THAT(error_of(root, {0x00, 0x01}), HasSubstr("no encapsulation header"));

  auto pl_cdr = payload;
  pl_cdr[1] = 0x03;
  EXPECT_THAT(error_of(root, pl_cdr), HasSubstr("unsupported encapsulation 0x0003"));

  const auto all_schema = parse_idl(kAllTypes);
  const auto& all = *all_schema.find_struct("t::All");
  EXPECT_THAT(error_of(all, serialize_all(Cdr::LITTLE_ENDIANNESS, 5)),
              HasSubstr("sequence length 5 exceeds its bound 4"));
  EXPECT_THAT(error_of(all, serialize_all(Cdr::LITTLE_ENDIANNESS, 5)), HasSubstr("(member bounded)"));

  // Trailing padding is fine.
  payload.insert(payload.end(), {0, 0, 0});
  EXPECT_EQ(error_of(root, payload), "");
}

}  // namespace
