// hyq::idl::CsvLayout: column names and cells of the project's types.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "cdr_test_payloads.hpp"
#include "hyq/idl/csv.hpp"
#include "hyq/msgs/idl_schemas.hpp"

namespace {

using hyq::idl::csv_escape;
using hyq::idl::CsvLayout;
using hyq::idl::decode_cdr;
using hyq::idl::parse_idl;

std::size_t column(const CsvLayout& layout, const std::string& name) {
  const auto& c = layout.columns();
  const auto it = std::find(c.begin(), c.end(), name);
  if (it == c.end()) throw std::runtime_error("no column " + name);
  return static_cast<std::size_t>(it - c.begin());
}

TEST(CsvLayout, JointStateColumnsAndCells) {
  const auto schema = parse_idl(hyq::msgs::idl_schema("hyq::msg::JointState"));
  const auto& root = *schema.find_struct("hyq::msg::JointState");
  const CsvLayout layout(root);
  const auto& cols = layout.columns();
  ASSERT_GE(cols.size(), 39u);
  EXPECT_EQ(cols[0], "header.stamp_ns");
  EXPECT_EQ(cols[1], "header.seq");
  EXPECT_EQ(cols[2], "header.session_id");
  for (const char* array : {"q", "qd", "tau"}) {
    const std::size_t first = column(layout, std::string(array) + "[0]");
    for (int i = 0; i < 12; ++i) EXPECT_EQ(cols.at(first + i), std::string(array) + "[" + std::to_string(i) + "]");
  }

  const hyq::msg::JointState msg = hyq::test::make_joint_state(1);
  const auto payload = hyq::test::serialize_dds<hyq::msg::JointStatePubSubType>(msg);
  std::vector<std::string> cells;
  layout.row(decode_cdr(root, payload.data(), payload.size()), cells);
  ASSERT_EQ(cells.size(), cols.size());
  EXPECT_EQ(cells[column(layout, "header.stamp_ns")], std::to_string(msg.header().stamp_ns()));
  EXPECT_EQ(cells[column(layout, "header.session_id")], std::to_string(msg.header().session_id()));
  for (int i = 0; i < 12; ++i) {
    // %.17g: the text reads back as the very same double.
    const std::string& cell = cells[column(layout, "qd[" + std::to_string(i) + "]")];
    EXPECT_EQ(std::strtod(cell.c_str(), nullptr), msg.qd()[i]) << cell;
    char expected[64];
    std::snprintf(expected, sizeof expected, "%.17g", msg.qd()[i]);
    EXPECT_EQ(cell, expected);
  }
  for (int i = 0; i < 12; ++i) {
    const std::string& cell = cells[column(layout, "q[" + std::to_string(i) + "]")];
    EXPECT_EQ(cell[0] == '-', std::signbit(msg.q()[i])) << "the sign survives, also of -0: " << cell;
  }
}

TEST(CsvLayout, StatusBoundedSequenceEnumStrings) {
  const auto schema = parse_idl(hyq::msgs::idl_schema("hyq::msg::Status"));
  const auto& root = *schema.find_struct("hyq::msg::Status");
  const CsvLayout layout(root);
  const auto& cols = layout.columns();
  // header (3) + 13 scalars + counters.size + 16 x (name, value)
  EXPECT_EQ(cols.size(), 3u + 13u + 1u + 32u);
  const std::size_t size_col = column(layout, "counters.size");
  EXPECT_EQ(cols.at(size_col + 1), "counters[0].name");
  EXPECT_EQ(cols.at(size_col + 2), "counters[0].value");
  EXPECT_EQ(cols.back(), "counters[15].value");

  const hyq::msg::Status msg = hyq::test::make_status(3);
  const auto payload = hyq::test::serialize_dds<hyq::msg::StatusPubSubType>(msg);
  std::vector<std::string> cells;
  layout.row(decode_cdr(root, payload.data(), payload.size()), cells);
  ASSERT_EQ(cells.size(), cols.size());
  EXPECT_EQ(cells[column(layout, "name")], "recorder-1");
  EXPECT_EQ(cells[column(layout, "host")], "hyq-pc, \"lab\"");
  // An enum shows its enumerator's name, an octet its number.
  const bool state_is_enum = root.find_member("state")->type.kind == hyq::idl::Type::Kind::kEnum;
  EXPECT_EQ(cells[column(layout, "state")], state_is_enum ? "PROCESS_DEGRADED" : "3");
  EXPECT_EQ(cells[column(layout, "pid")], "4242");
  EXPECT_EQ(cells[column(layout, "loop_period_mean_us")], "1000.0625");
  EXPECT_EQ(cells[size_col], "3");
  EXPECT_EQ(cells[column(layout, "counters[0].name")], "rejected_stale");
  EXPECT_EQ(cells[column(layout, "counters[1].value")], std::to_string(msg.counters()[1].value()));
  EXPECT_EQ(cells[column(layout, "counters[2].name")], "x");
  for (std::size_t i = column(layout, "counters[3].name"); i < cells.size(); ++i)
    EXPECT_EQ(cells[i], "") << cols[i] << ": unused slots stay empty";
}

TEST(CsvLayout, UnboundedSequencesMultiDimArraysAndFormats) {
  const auto schema = parse_idl(R"(
    enum Mode { OFF, ON };
    struct P { short x; short y; };
    struct S {
      boolean flag; float f; char letter; octet o; int8 i8; Mode mode; Mode bad;
      double m[2][2];
      sequence<double> samples;
      sequence<P> points;
      sequence<P, 2> two;
    };)");
  const auto& root = *schema.find_struct("S");
  const CsvLayout layout(root);
  EXPECT_EQ(layout.columns(), (std::vector<std::string>{"flag", "f", "letter", "o", "i8", "mode", "bad", "m[0][0]",
                                                        "m[0][1]", "m[1][0]", "m[1][1]", "samples", "points",
                                                        "two.size", "two[0].x", "two[0].y", "two[1].x", "two[1].y"}));

  using hyq::idl::Primitive;
  using hyq::idl::Value;
  auto list = [](std::vector<Value> v) { return Value::make_list(std::move(v)); };
  const auto* p = schema.find_struct("P");
  auto point = [&](int x, int y) {
    return Value::make_struct(p, {Value::make_int(x, Primitive::kInt16), Value::make_int(y, Primitive::kInt16)});
  };
  const auto* mode = schema.find_enum("Mode");
  const Value v = Value::make_struct(
      &root, {Value::make_bool(true), Value::make_float(0.1f, Primitive::kFloat32),
              Value::make_int('A', Primitive::kChar), Value::make_uint(255, Primitive::kOctet),
              Value::make_int(-128, Primitive::kInt8), Value::make_enum(1, mode), Value::make_enum(7, mode),
              list({list({Value::make_float(1, Primitive::kFloat64), Value::make_float(2, Primitive::kFloat64)}),
                    list({Value::make_float(3, Primitive::kFloat64), Value::make_float(0.1, Primitive::kFloat64)})}),
              list({Value::make_float(0.5, Primitive::kFloat64), Value::make_float(-2, Primitive::kFloat64)}),
              list({point(1, 2), point(3, 4)}), list({point(5, 6)})});
  std::vector<std::string> cells;
  layout.row(v, cells);
  EXPECT_EQ(cells, (std::vector<std::string>{"1", "0.100000001", "A", "255", "-128", "ON", "7", "1", "2", "3",
                                             "0.10000000000000001", "0.5;-2", "1;2;3;4", "1", "5", "6", "", ""}));
}

TEST(CsvLayout, Escape) {
  EXPECT_EQ(csv_escape("plain"), "plain");
  EXPECT_EQ(csv_escape(""), "");
  EXPECT_EQ(csv_escape("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_escape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_escape("two\nlines"), "\"two\nlines\"");
}

}  // namespace
