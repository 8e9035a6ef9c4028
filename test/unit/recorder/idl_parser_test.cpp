// hyq::idl::parse_idl on the project's real schemas and on the corners of
// the supported IDL subset.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hyq/idl/idl.hpp"
#include "hyq/msgs/idl_schemas.hpp"

namespace {

using hyq::idl::IdlError;
using hyq::idl::parse_idl;
using hyq::idl::Primitive;
using hyq::idl::StructDef;
using hyq::idl::Type;
using ::testing::HasSubstr;

const char* const kTopicTypes[] = {
    "hyq::msg::JointState",         "hyq::msg::Imu",           "hyq::msg::TorqueCommand", "hyq::msg::BaseState",
    "hyq::msg::ImpedanceReference", "hyq::msg::BalancerState", "hyq::msg::MotionCommand", "hyq::msg::GroundTruth",
    "hyq::msg::Disturbance",        "hyq::msg::SimControl",    "hyq::msg::Status",
};

const hyq::idl::Member& member(const StructDef& s, const char* name) {
  const auto* m = s.find_member(name);
  if (m == nullptr) throw std::runtime_error(s.name + " has no member " + name);
  return *m;
}

bool is_primitive(const Type& t, Primitive p) { return t.kind == Type::Kind::kPrimitive && t.primitive == p; }

bool is_array_of(const Type& t, std::uint32_t n, Primitive p) {
  return t.kind == Type::Kind::kArray && t.size == n && is_primitive(*t.element, p);
}

TEST(IdlParser, EveryProjectSchemaParses) {
  for (const char* name : kTopicTypes) {
    SCOPED_TRACE(name);
    const char* text = hyq::msgs::idl_schema(name);
    ASSERT_NE(text, nullptr);
    const auto schema = parse_idl(text);
    const StructDef* root = schema.find_struct(name);
    ASSERT_NE(root, nullptr);
    EXPECT_TRUE(root->defined);
    ASSERT_FALSE(root->members.empty());
    // Every topic type starts with the common header.
    const auto& header = root->members.front();
    EXPECT_EQ(header.name, "header");
    ASSERT_EQ(header.type.kind, Type::Kind::kStruct);
    EXPECT_EQ(header.type.struct_def->name, "hyq::msg::MessageHeader");
    EXPECT_EQ(schema.find_struct("::hyq::msg::MessageHeader"), header.type.struct_def);
  }
}

TEST(IdlParser, JointState) {
  const auto schema = parse_idl(hyq::msgs::idl_schema("hyq::msg::JointState"));
  const StructDef& header = *schema.find_struct("hyq::msg::MessageHeader");
  ASSERT_EQ(header.members.size(), 3u);
  for (const char* m : {"stamp_ns", "seq", "session_id"})
    EXPECT_TRUE(is_primitive(member(header, m).type, Primitive::kUInt64)) << m;
  const StructDef& js = *schema.find_struct("hyq::msg::JointState");
  for (const char* m : {"q", "qd", "tau"}) {
    EXPECT_TRUE(is_array_of(member(js, m).type, 12, Primitive::kFloat64)) << m;
    EXPECT_EQ(hyq::idl::type_name(member(js, m).type), "double[12]");
  }
  // Members keep their declaration order.
  EXPECT_EQ(js.members.front().name, "header");
  EXPECT_EQ(js.members.back().name, "tau");
}

TEST(IdlParser, Status) {
  const auto schema = parse_idl(hyq::msgs::idl_schema("hyq::msg::Status"));
  const StructDef& status = *schema.find_struct("hyq::msg::Status");
  const auto& name = member(status, "name");
  EXPECT_TRUE(name.key) << "@key string<48> name";
  EXPECT_EQ(name.type.kind, Type::Kind::kString);
  EXPECT_EQ(name.type.size, 48u);
  EXPECT_FALSE(member(status, "host").key);
  EXPECT_EQ(member(status, "detail").type.size, 128u);
  EXPECT_TRUE(is_primitive(member(status, "pid").type, Primitive::kUInt32));
  EXPECT_TRUE(is_primitive(member(status, "wall_time_ns").type, Primitive::kUInt64));
  EXPECT_TRUE(is_primitive(member(status, "exec_time_max_us").type, Primitive::kFloat64));

  // ProcessState: an enum, or octet constants (both forms are in use).
  const auto& state = member(status, "state").type;
  if (state.kind == Type::Kind::kEnum) {
    EXPECT_EQ(state.enum_def->name, "hyq::msg::ProcessState");
    ASSERT_EQ(state.enum_def->enumerators.size(), 5u);
    EXPECT_STREQ(state.enum_def->name_of(0), "PROCESS_STARTING");
    EXPECT_STREQ(state.enum_def->name_of(3), "PROCESS_DEGRADED");
    EXPECT_STREQ(state.enum_def->name_of(4), "PROCESS_STOPPING");
    EXPECT_EQ(state.enum_def->name_of(5), nullptr);
  } else {
    EXPECT_TRUE(is_primitive(state, Primitive::kOctet));
    ASSERT_NE(schema.find_constant("hyq::msg::PROCESS_DEGRADED"), nullptr);
    EXPECT_EQ(schema.find_constant("hyq::msg::PROCESS_DEGRADED")->integer, 3);
    EXPECT_EQ(schema.find_constant("hyq::msg::PROCESS_STOPPING")->integer, 4);
  }

  const auto& counters = member(status, "counters").type;
  ASSERT_EQ(counters.kind, Type::Kind::kSequence);
  EXPECT_EQ(counters.size, 16u);
  ASSERT_EQ(counters.element->kind, Type::Kind::kStruct);
  EXPECT_EQ(hyq::idl::type_name(counters), "sequence<hyq::msg::Counter, 16>");
  const StructDef& counter = *counters.element->struct_def;
  EXPECT_EQ(member(counter, "name").type.size, 32u);
  EXPECT_TRUE(is_primitive(member(counter, "value").type, Primitive::kUInt64));
}

TEST(IdlParser, MotionCommand) {
  const auto schema = parse_idl(hyq::msgs::idl_schema("hyq::msg::MotionCommand"));
  const StructDef& mc = *schema.find_struct("hyq::msg::MotionCommand");
  // MotionMode and StancePair (the latter from the inlined
  // BalancerState.idl): enums, or octet constants.
  const Type& mode = member(mc, "mode").type;
  if (mode.kind == Type::Kind::kEnum) {
    EXPECT_EQ(mode.enum_def->enumerators.size(), 10u);
    EXPECT_STREQ(mode.enum_def->name_of(9), "MOTION_BALANCE");
    EXPECT_EQ(member(mc, "stance_pair").type.enum_def, schema.find_enum("hyq::msg::StancePair"));
  } else {
    EXPECT_TRUE(is_primitive(mode, Primitive::kOctet));
    EXPECT_EQ(schema.find_constant("hyq::msg::MOTION_BALANCE")->integer, 9);
    EXPECT_EQ(schema.find_constant("hyq::msg::STANCE_RF_LH")->integer, 2);
  }
  EXPECT_TRUE(is_primitive(member(mc, "y_h_preview_len").type, Primitive::kUInt16));
  EXPECT_TRUE(is_array_of(member(mc, "y_h_preview").type, 128, Primitive::kFloat64));
  EXPECT_TRUE(is_array_of(member(mc, "ydd_m_ff").type, 10, Primitive::kFloat64));
  EXPECT_NE(schema.find_struct("hyq::msg::BalancerState"), nullptr);
}

TEST(IdlParser, PrimitiveSpellings) {
  const auto schema = parse_idl(R"(
    struct P {
      boolean b; octet o; char c; short s; unsigned short us; long l; unsigned long ul;
      long long ll; unsigned long long ull; float f; double d;
      int8 i8; uint8 u8; int16 i16; uint16 u16; int32 i32; uint32 u32; int64 i64; uint64 u64;
      string str; string<10> bstr;
    };)");
  const StructDef& p = *schema.find_struct("P");
  const std::pair<const char*, Primitive> expected[] = {
      {"b", Primitive::kBool},     {"o", Primitive::kOctet},   {"c", Primitive::kChar},     {"s", Primitive::kInt16},
      {"us", Primitive::kUInt16},  {"l", Primitive::kInt32},   {"ul", Primitive::kUInt32},  {"ll", Primitive::kInt64},
      {"ull", Primitive::kUInt64}, {"f", Primitive::kFloat32}, {"d", Primitive::kFloat64},  {"i8", Primitive::kInt8},
      {"u8", Primitive::kOctet},   {"i16", Primitive::kInt16}, {"u16", Primitive::kUInt16}, {"i32", Primitive::kInt32},
      {"u32", Primitive::kUInt32}, {"i64", Primitive::kInt64}, {"u64", Primitive::kUInt64},
  };
  for (const auto& [name, prim] : expected) EXPECT_TRUE(is_primitive(member(p, name).type, prim)) << name;
  EXPECT_EQ(member(p, "str").type.kind, Type::Kind::kString);
  EXPECT_EQ(member(p, "str").type.size, 0u);
  EXPECT_EQ(member(p, "bstr").type.size, 10u);
}

TEST(IdlParser, CommentsAnnotationsPreprocessor) {
  const auto schema = parse_idl(R"(#ifndef GUARD
#define GUARD \
   continued
#include "Other.idl"
// line comment with struct X { };
/* block comment
   struct Y { long y; }; */
@annotation MyAnnotation { long n; };
module a { /* inline */ module b {
  @final @topic(name = "x/y", platform = "dds")
  struct S {
    @key @id(1) long id;                       // trailing comment
    @default(value = 3) @verbatim(language = "c++", text = "a)b(") double v;
    @key(FALSE) short not_key;
    @unit("m") @range(min = 0, max = 10) float w;
  };
}; };
#endif
)");
  const StructDef* s = schema.find_struct("a::b::S");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->members.size(), 4u);
  EXPECT_TRUE(member(*s, "id").key);
  EXPECT_FALSE(member(*s, "v").key);
  EXPECT_FALSE(member(*s, "not_key").key);
  EXPECT_TRUE(is_primitive(member(*s, "w").type, Primitive::kFloat32));
  EXPECT_EQ(schema.find_struct("X"), nullptr);
  EXPECT_EQ(schema.find_struct("Y"), nullptr);
  EXPECT_EQ(schema.structs().size(), 1u);
}

TEST(IdlParser, ConstantsArraysSequencesTypedefs) {
  const auto schema = parse_idl(R"(
    module m {
      const long N = 2 * 3 + 1;            // 7
      const unsigned long M = (N - 1) / 2; // 3
      const long HEX = 0x10;
      const long OCT = 010;
      const double PI = 3.14159;
      const string NAME = "hyq" "_" "trace";
      const boolean YES = TRUE;
      typedef double Vec3[M];
      typedef sequence<long, N> Longs;
      module inner {
        struct T {
          double grid[N][2][M];
          Vec3 points[2];
          Longs longs;
          sequence<sequence<octet, 4> > nested;
          sequence<Vec3> vectors;
          string<HEX> text;
          char letters[OCT];
        };
      };
    };)");
  EXPECT_EQ(schema.find_constant("m::N")->integer, 7);
  EXPECT_EQ(schema.find_constant("m::M")->integer, 3);
  EXPECT_EQ(schema.find_constant("m::HEX")->integer, 16);
  EXPECT_EQ(schema.find_constant("m::OCT")->integer, 8);
  EXPECT_DOUBLE_EQ(schema.find_constant("m::PI")->real, 3.14159);
  EXPECT_EQ(schema.find_constant("m::NAME")->text, "hyq_trace");
  EXPECT_TRUE(schema.find_constant("::m::YES")->boolean);

  const StructDef& t = *schema.find_struct("m::inner::T");
  EXPECT_EQ(hyq::idl::type_name(member(t, "grid").type), "double[7][2][3]");
  const Type& grid = member(t, "grid").type;
  EXPECT_EQ(grid.size, 7u);
  EXPECT_EQ(grid.element->size, 2u);
  EXPECT_TRUE(is_array_of(*grid.element->element, 3, Primitive::kFloat64));
  EXPECT_EQ(hyq::idl::type_name(member(t, "points").type), "double[2][3]");
  EXPECT_EQ(hyq::idl::type_name(member(t, "longs").type), "sequence<long, 7>");
  EXPECT_EQ(hyq::idl::type_name(member(t, "nested").type), "sequence<sequence<octet, 4>>");
  EXPECT_EQ(hyq::idl::type_name(member(t, "vectors").type), "sequence<double[3]>");
  EXPECT_EQ(hyq::idl::type_name(member(t, "text").type), "string<16>");
  EXPECT_EQ(hyq::idl::type_name(member(t, "letters").type), "char[8]");
}

TEST(IdlParser, ScopesEnumsInheritanceForwardDeclarations) {
  const auto schema = parse_idl(R"(
    module outer {
      enum Color { RED, @value(10) GREEN, BLUE, };
      struct Base { long id; };
      module inner {
        struct Later;
        enum Color { CYAN };                // shadows outer::Color in here
        struct Derived : outer::Base {
          Color local;                      // inner::Color
          ::outer::Color global;
          outer::Color relative;
          sequence<Later> later;
        };
        struct Later { double x; };
        const long FIRST = ::outer::BLUE;   // enumerators live in the enclosing scope
      };
    };)");
  const StructDef& d = *schema.find_struct("outer::inner::Derived");
  ASSERT_EQ(d.members.size(), 5u);
  EXPECT_EQ(d.members[0].name, "id") << "base members first";
  EXPECT_EQ(member(d, "local").type.enum_def->name, "outer::inner::Color");
  EXPECT_EQ(member(d, "global").type.enum_def->name, "outer::Color");
  EXPECT_EQ(member(d, "relative").type.enum_def->name, "outer::Color");
  const auto& color = *schema.find_enum("outer::Color");
  EXPECT_EQ(color.enumerators[0].value, 0);
  EXPECT_EQ(color.enumerators[1].value, 10);
  EXPECT_EQ(color.enumerators[2].value, 11);
  EXPECT_EQ(schema.find_constant("outer::inner::FIRST")->integer, 11);
  const StructDef* later = member(d, "later").type.element->struct_def;
  EXPECT_TRUE(later->defined);
  EXPECT_EQ(later, schema.find_struct("outer::inner::Later"));
  EXPECT_EQ(later->members.size(), 1u);
}

std::string error_of(const char* text) {
  try {
    parse_idl(text);
  } catch (const IdlError& e) {
    return e.what();
  }
  return "";
}

TEST(IdlParser, ErrorsNameTheLine) {
  EXPECT_THAT(error_of("struct A {\n  long x\n};"), HasSubstr("line 3:1: expected ';'"));
  EXPECT_THAT(error_of("struct A {\n  Unknown u;\n};"), HasSubstr("line 2:3: unknown type 'Unknown'"));
  EXPECT_THAT(error_of("module m {\n union U switch (long) { case 1: long a; }; };"),
              HasSubstr("line 2:2: unsupported IDL construct 'union'"));
  EXPECT_THAT(error_of("struct A { long x; /* open"), HasSubstr("unterminated /* comment"));
  EXPECT_THAT(error_of("struct A { double d[0]; };"), HasSubstr("array size out of range"));
  EXPECT_THAT(error_of("struct A { long x; long x; };"), HasSubstr("duplicate member 'x'"));
  EXPECT_THAT(error_of("struct A { long x; }; struct A { long y; };"), HasSubstr("already defined"));
  EXPECT_THAT(error_of("struct A { wstring w; };"), HasSubstr("unsupported type 'wstring'"));
  EXPECT_THAT(error_of("struct A { long double d; };"), HasSubstr("unsupported type 'long double'"));
  EXPECT_THAT(error_of("struct A { @optional long x; };"), HasSubstr("@optional"));
  EXPECT_THAT(error_of("const long N = 1 / 0;"), HasSubstr("division by zero"));
  EXPECT_THAT(error_of("struct A { string<N> s; };"), HasSubstr("unknown constant 'N'"));
  EXPECT_THAT(error_of("module m { struct A { long x; };"), HasSubstr("missing '}' closing module m"));
}

}  // namespace
