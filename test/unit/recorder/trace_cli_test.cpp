// hyq_trace info / csv, end to end on a trace with the project's real types.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "robot_trace.hpp"
#include "test_util.hpp"

namespace {

using hyq::test::quote;
using hyq::test::RobotTrace;
using hyq::test::run;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class TraceCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new hyq::test::TempDir();
    trace_ = dir_->file("robot.mcap");
    RobotTrace::write(trace_);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string trace_cmd(const std::string& args) { return quote(HYQ_TRACE_EXE) + " " + args; }

  static hyq::test::TempDir* dir_;
  static std::string trace_;
};
hyq::test::TempDir* TraceCli::dir_ = nullptr;
std::string TraceCli::trace_;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Splits one CSV line (RFC 4180 quoting, no embedded newlines).
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

TEST_F(TraceCli, InfoTable) {
  const auto r = run(trace_cmd("info " + quote(trace_)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("library:   hyq_recorder test"));
  EXPECT_THAT(r.output, HasSubstr("messages:  628"));  // 500 + 125 + 3
  EXPECT_THAT(r.output, HasSubstr("start:     5.000050000 s"));
  std::string joint_state_row, status_row, disturbance_row;
  for (const std::string& line : lines_of(r.output)) {
    if (line.rfind("hyq/robot/joint_state", 0) == 0) joint_state_row = line;
    if (line.rfind("hyq/system/status", 0) == 0) status_row = line;
    if (line.rfind("hyq/sim/disturbance", 0) == 0) disturbance_row = line;
  }
  EXPECT_THAT(joint_state_row, HasSubstr("hyq::msg::JointState"));
  EXPECT_THAT(joint_state_row, HasSubstr(" 500 "));
  EXPECT_THAT(joint_state_row, HasSubstr("1000.000"));
  EXPECT_THAT(joint_state_row, HasSubstr("5.000050000  5.499050000"));
  EXPECT_THAT(status_row, HasSubstr("hyq::msg::Status"));
  EXPECT_THAT(status_row, HasSubstr("5.000"));  // 3 messages over 0.4 s
  EXPECT_THAT(disturbance_row, HasSubstr(" 0 "));
}

TEST_F(TraceCli, InfoJson) {
  const auto r = run(trace_cmd("info --json " + quote(trace_)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, StartsWith("{"));
  EXPECT_THAT(r.output, HasSubstr("\"message_count\": 628,"));
  EXPECT_THAT(r.output, HasSubstr("\"start_time_ns\": 5000050000,"));
  EXPECT_THAT(r.output, HasSubstr("{\"topic\": \"hyq/robot/joint_state\", \"type\": \"hyq::msg::JointState\", "
                                  "\"message_encoding\": \"cdr\", \"message_count\": 500, \"rate_hz\": 1000.000, "
                                  "\"first_log_time_ns\": 5000050000, \"last_log_time_ns\": 5499050000}"));
  EXPECT_THAT(r.output, HasSubstr("\"message_count\": 0, \"rate_hz\": null, \"first_log_time_ns\": null"));
}

TEST_F(TraceCli, CsvJointState) {
  const std::string out = dir_->file("js.csv");
  const auto r = run(trace_cmd("csv " + quote(trace_) + " hyq/robot/joint_state -o " + quote(out)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = lines_of(hyq::test::read_text(out));
  ASSERT_EQ(lines.size(), 1u + RobotTrace::kJointStates);
  EXPECT_THAT(lines[0], StartsWith("log_time_ns,publish_time_ns,header.stamp_ns,header.seq,header.session_id,"));
  EXPECT_THAT(lines[0], HasSubstr(",q[0],q[1],q[2],q[3],q[4],q[5],q[6],q[7],q[8],q[9],q[10],q[11],qd[0],"));
  const auto header = cells_of(lines[0]);
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (int i : {0, 1, 250, RobotTrace::kJointStates - 1}) {
    SCOPED_TRACE(i);
    const auto cells = cells_of(lines[1 + i]);
    ASSERT_EQ(cells.size(), header.size());
    const hyq::msg::JointState expected = hyq::test::make_joint_state(i);
    const std::uint64_t t = RobotTrace::joint_state_time(i);
    EXPECT_EQ(cells[0], std::to_string(t + 50'000));
    EXPECT_EQ(cells[1], std::to_string(t));
    EXPECT_EQ(cells[col("header.stamp_ns")], std::to_string(t));
    EXPECT_EQ(cells[col("header.seq")], std::to_string(expected.header().seq()));
    for (int k = 0; k < 12; ++k) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", expected.tau()[k]);
      EXPECT_EQ(cells[col("tau[" + std::to_string(k) + "]")], buf);
    }
  }
}

TEST_F(TraceCli, CsvStatusToStdout) {
  const auto r = run(trace_cmd("csv " + quote(trace_) + " hyq/system/status"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The detail string holds a newline: split on rows that start with a time.
  // state: an enum (its name) or an octet (its number).
  const std::string before = ",recorder-1,\"hyq-pc, \"\"lab\"\"\",4242,7,";
  const std::string after = ",\"watchdog: no torque command for 12 ms\nholding\",";
  EXPECT_THAT(r.output, AnyOf(HasSubstr(before + "PROCESS_DEGRADED" + after), HasSubstr(before + "3" + after)));
  EXPECT_THAT(r.output, HasSubstr(",counters.size,counters[0].name,counters[0].value,counters[1].name,"));
  std::size_t rows = 0;
  for (const std::string& line : lines_of(r.output))
    if (line.rfind("5", 0) == 0) ++rows;  // log times start with 5 s
  EXPECT_EQ(rows, static_cast<std::size_t>(RobotTrace::kStatuses));
}

TEST_F(TraceCli, CsvMotionCommand) {
  const auto r = run(trace_cmd("csv " + quote(trace_) + " hyq/motion/command"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = lines_of(r.output);
  ASSERT_EQ(lines.size(), 1u + RobotTrace::kMotionCommands);
  EXPECT_THAT(lines[1], AnyOf(HasSubstr(",MOTION_TOUCH_DOWN_23,STANCE_RF_LH,0.0040000000000000001,97,"),
                              HasSubstr(",8,2,0.0040000000000000001,97,")));
  EXPECT_THAT(lines[0], HasSubstr(",y_h_preview[127],y_m_ref[0],"));
}

TEST_F(TraceCli, Errors) {
  auto r = run(trace_cmd("csv " + quote(trace_) + " hyq/no/such"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("no topic 'hyq/no/such'"));
  EXPECT_THAT(r.output, HasSubstr("hyq/robot/joint_state"));

  const std::string missing = dir_->file("missing.mcap");
  r = run(trace_cmd("info " + quote(missing)));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("hyq_trace: " + missing + ": cannot open"));

  const std::string cut = dir_->file("cut.mcap");
  auto bytes = hyq::test::read_bytes(trace_);
  bytes.resize(bytes.size() / 2);
  hyq::test::write_bytes(cut, bytes);
  r = run(trace_cmd("info " + quote(cut)));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(cut + ": truncated"));

  r = run(trace_cmd("frobnicate"));
  EXPECT_NE(r.exit_code, 0);
  r = run(trace_cmd("--help"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("info"));
  EXPECT_THAT(r.output, HasSubstr("csv"));
}

}  // namespace

TEST_F(TraceCli, RecoverAnUnfinishedTrace) {
  // a trace cut short, as a killed recorder leaves it
  std::vector<std::uint8_t> bytes = hyq::test::read_bytes(trace_);
  bytes.resize(bytes.size() * 7 / 10);
  const std::string part = dir_->file("unfinished.mcap.part");
  hyq::test::write_bytes(part, bytes);

  const auto info = run(trace_cmd("info " + quote(part)));
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_THAT(info.output, HasSubstr("hyq_trace recover " + part));

  const auto r = run(trace_cmd("recover " + quote(part)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string recovered = dir_->file("unfinished.mcap");
  EXPECT_THAT(r.output, StartsWith(recovered + ": "));
  EXPECT_THAT(r.output, HasSubstr(" channels in "));
  EXPECT_THAT(r.output, HasSubstr("the rest is lost, from an incomplete"));
  const auto again = run(trace_cmd("recover " + quote(part)));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_THAT(again.output, HasSubstr("exists (--force replaces it)"));

  const auto recovered_info = run(trace_cmd("info " + quote(recovered)));
  EXPECT_EQ(recovered_info.exit_code, 0) << recovered_info.output;
  EXPECT_THAT(recovered_info.output, HasSubstr("hyq/robot/joint_state"));
}
