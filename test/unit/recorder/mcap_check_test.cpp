// The independent reader check: test/tools/mcap_check.mjs (@mcap/core) on
// files written by hyq::mcap::Writer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "hyq/mcap/recover.hpp"
#include "robot_trace.hpp"
#include "test_util.hpp"

namespace {

using hyq::test::quote;
using hyq::test::run;
using ::testing::HasSubstr;

class McapCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(std::string(HYQ_TOOLS_DIR) + "/node_modules"))
      GTEST_SKIP() << "test/tools/node_modules is absent: run npm ci --prefix test/tools";
  }
  static hyq::test::CommandResult check(const std::string& file) {
    return run(quote(HYQ_NODE_EXE) + " " + quote(std::string(HYQ_TOOLS_DIR) + "/mcap_check.mjs") + " " + quote(file));
  }
  hyq::test::TempDir dir_;
};

TEST_F(McapCheck, RobotTraceIsValid) {
  const std::string path = dir_.file("robot.mcap");
  hyq::test::RobotTrace::write(path, 8 * 1024);
  const auto r = check(path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("hyq/robot/joint_state: hyq::msg::JointState [cdr] 500 messages"));
  EXPECT_THAT(r.output, HasSubstr("hyq/system/status: hyq::msg::Status [cdr] 3 messages"));
  EXPECT_THAT(r.output, HasSubstr("hyq/motion/command: hyq::msg::MotionCommand [cdr] 125 messages"));
  EXPECT_THAT(r.output, HasSubstr("hyq/sim/disturbance: hyq::msg::Disturbance [cdr] 0 messages"));
  EXPECT_THAT(r.output, HasSubstr("hyq::msg::JointState [omgidl]"));
  EXPECT_THAT(r.output, HasSubstr("messages: 628"));
  EXPECT_THAT(r.output, HasSubstr("\nok\n"));
}

TEST_F(McapCheck, EmptyAndSingleChunkFiles) {
  const std::string empty = dir_.file("empty.mcap");
  {
    hyq::mcap::Writer writer;
    writer.open(empty);
  }
  auto r = check(empty);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("messages: 0, chunks: 0"));

  const std::string single = dir_.file("single.mcap");
  hyq::test::RobotTrace::write(single, 64 * 1024 * 1024);
  r = check(single);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("messages: 628, chunks: 1"));
}

TEST_F(McapCheck, DetectsCorruptionAndWrongStatistics) {
  const std::string path = dir_.file("robot.mcap");
  hyq::test::RobotTrace::write(path);
  const auto good = hyq::test::read_bytes(path);

  // A flipped byte in the first chunk: the chunk CRC fails.
  auto bytes = good;
  bytes.at(300) ^= 0x10;
  const std::string corrupt = dir_.file("corrupt.mcap");
  hyq::test::write_bytes(corrupt, bytes);
  auto r = check(corrupt);
  EXPECT_NE(r.exit_code, 0) << r.output;

  // Statistics message_count off by one (summary CRC zeroed, i.e. "not
  // available", so that only the statistics are wrong).
  bytes = good;
  const std::uint64_t summary_start = hyq::test::get_u64(bytes, bytes.size() - 8 - 29 + 9);
  std::size_t at = summary_start;
  while (bytes.at(at) != 0x0B) at += 9 + hyq::test::get_u64(bytes, at + 1);  // find Statistics
  hyq::test::put_u64(bytes, at + 9, hyq::test::get_u64(bytes, at + 9) + 1);
  hyq::test::put_u32(bytes, bytes.size() - 8 - 4, 0);
  const std::string lying = dir_.file("lying.mcap");
  hyq::test::write_bytes(lying, bytes);
  r = check(lying);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("statistics messageCount is 629, but the file has 628"));

  // Truncated: unreadable.
  bytes = good;
  bytes.resize(bytes.size() - 20);
  const std::string cut = dir_.file("cut.mcap");
  hyq::test::write_bytes(cut, bytes);
  r = check(cut);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot read"));
}

}  // namespace

TEST_F(McapCheck, ARecoveredTraceIsValid) {
  const std::string path = dir_.file("robot.mcap");
  hyq::test::RobotTrace::write(path, 8 * 1024);
  std::vector<std::uint8_t> bytes = hyq::test::read_bytes(path);
  bytes.resize(bytes.size() / 2);
  hyq::test::write_bytes(path + ".part", bytes);
  const hyq::mcap::RecoveryReport report = hyq::mcap::recover(path + ".part", dir_.file("recovered.mcap"));
  ASSERT_GT(report.messages, 100u);
  const auto r = check(dir_.file("recovered.mcap"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("messages: " + std::to_string(report.messages)));
  EXPECT_THAT(r.output, HasSubstr("\nok\n"));
}
