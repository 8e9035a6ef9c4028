#pragma once
// A type tree for the OMG IDL subset the project's schemas use (MCAP schema
// encoding "omgidl": one self-contained IDL text), and its parser.
//
// Supported: module, struct (also forward declarations and single
// inheritance), enum (with @value), typedef, const (integer expressions with
// + - * / % and parentheses, also float/string/boolean constants), fixed
// arrays (also multi-dimensional), sequence<T> and sequence<T, N>,
// string and string<N>, the primitive types boolean octet char short
// "unsigned short" long "unsigned long" "long long" "unsigned long long"
// float double int8 uint8 int16 uint16 int32 uint32 int64 uint64;
// annotations (@key is recorded, the others are skipped); // and /* */
// comments; preprocessor lines (#include, #ifndef...) are ignored.
// Not supported (a clear IdlError): union, bitmask, bitset, map, wchar,
// wstring, long double, fixed, interfaces.
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hyq::idl {

enum class Primitive {
  kBool,
  kOctet,  // also uint8
  kChar,
  kInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64,
};

// Size in bytes (also the XCDR1 alignment) of a primitive.
std::size_t primitive_size(Primitive p);
// IDL spelling, e.g. "unsigned long long".
const char* primitive_name(Primitive p);

struct StructDef;
struct EnumDef;

// The type of a member, typedef or element. Array dimensions are types too:
// double m[3][4] is Array(3, Array(4, double)).
struct Type {
  enum class Kind { kPrimitive, kString, kArray, kSequence, kStruct, kEnum };
  Kind kind = Kind::kPrimitive;
  Primitive primitive = Primitive::kInt32;  // kPrimitive
  std::uint32_t size = 0;                   // kArray: length; kString/kSequence: bound, 0 = unbounded
  std::shared_ptr<const Type> element;      // kArray, kSequence
  const StructDef* struct_def = nullptr;    // kStruct
  const EnumDef* enum_def = nullptr;        // kEnum
};

struct Member {
  std::string name;
  Type type;
  bool key = false;  // @key
};

struct StructDef {
  std::string name;  // fully qualified, e.g. "hyq::msg::JointState"
  std::vector<Member> members;
  bool defined = false;  // false while only forward-declared
  const Member* find_member(std::string_view member_name) const;
};

struct Enumerator {
  std::string name;
  std::int32_t value = 0;
};

struct EnumDef {
  std::string name;  // fully qualified
  std::vector<Enumerator> enumerators;
  // The enumerator's name, or nullptr if no enumerator has this value.
  const char* name_of(std::int32_t value) const;
};

// A const declaration's value.
struct Constant {
  enum class Kind { kInteger, kFloat, kString, kBool };
  Kind kind = Kind::kInteger;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;
  bool boolean = false;
};

// Thrown for a syntax error or an unsupported construct: "line L:C: ...".
class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The definitions of one IDL text. Movable, not copyable (types point into it).
class IdlSchema {
 public:
  IdlSchema() = default;
  IdlSchema(IdlSchema&&) = default;
  IdlSchema& operator=(IdlSchema&&) = default;
  IdlSchema(const IdlSchema&) = delete;
  IdlSchema& operator=(const IdlSchema&) = delete;

  // By fully qualified name; a leading "::" is optional. nullptr if absent.
  const StructDef* find_struct(std::string_view name) const;
  const EnumDef* find_enum(std::string_view name) const;
  const Constant* find_constant(std::string_view name) const;
  // In declaration order.
  const std::vector<std::unique_ptr<StructDef>>& structs() const { return structs_; }
  const std::vector<std::unique_ptr<EnumDef>>& enums() const { return enums_; }

 private:
  friend class Parser;
  std::vector<std::unique_ptr<StructDef>> structs_;
  std::vector<std::unique_ptr<EnumDef>> enums_;
  std::map<std::string, Type, std::less<>> typedefs_;
  std::map<std::string, Constant, std::less<>> constants_;
};

// Parses an IDL text; throws IdlError.
IdlSchema parse_idl(std::string_view text);

// Human-readable type, e.g. "double[12]", "sequence<hyq::msg::Counter, 16>".
std::string type_name(const Type& type);

}  // namespace hyq::idl
