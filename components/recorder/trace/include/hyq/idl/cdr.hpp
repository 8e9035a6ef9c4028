#pragma once
// Decoder of CDR payloads (MCAP message encoding "cdr") into dynamic values,
// driven by an IDL type tree.
//
// Wire format (XCDR1 / plain CDR, as Fast DDS writes it):
//  - a 4-byte encapsulation header: 0x00 0x01 = CDR little endian,
//    0x00 0x00 = CDR big endian, then 2 option bytes (ignored);
//  - each primitive aligned to its own size (1, 2, 4 or 8), relative to the
//    byte after the encapsulation header;
//  - boolean/octet/char: 1 byte; enum: 4 bytes (uint32);
//  - string: uint32 length including the terminating NUL, then the bytes;
//  - sequence: uint32 element count, then the elements;
//  - arrays and structs: their elements/members in order, nothing else.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hyq/idl/idl.hpp"

namespace hyq::idl {

// Thrown on a truncated or inconsistent payload.
class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A decoded value: a number, string, enum, struct or list (array/sequence).
class Value {
 public:
  enum class Kind { kBool, kInt, kUInt, kFloat, kString, kEnum, kStruct, kList };

  Kind kind() const { return kind_; }
  // For kBool/kInt/kUInt/kFloat: the IDL primitive it was decoded from.
  Primitive primitive() const { return primitive_; }

  // Scalars; each throws std::logic_error if the value is of another kind.
  // as_int()/as_uint() accept both signed and unsigned values that fit.
  bool as_bool() const;
  std::int64_t as_int() const;
  std::uint64_t as_uint() const;
  double as_double() const;  // also converts integers
  const std::string& as_string() const;
  std::int32_t enum_value() const;
  std::string_view enum_name() const;  // "" if the value has no enumerator
  const EnumDef* enum_def() const { return enum_def_; }

  // Structs: members by name, in declaration order; lists: elements.
  const StructDef* struct_def() const { return struct_def_; }
  const Value& operator[](std::string_view member) const;  // throws std::out_of_range
  const Value& operator[](std::size_t index) const;        // throws std::out_of_range
  std::size_t size() const { return items_.size(); }       // members or elements
  const std::vector<Value>& items() const { return items_; }

  static Value make_bool(bool v);
  static Value make_int(std::int64_t v, Primitive p);
  static Value make_uint(std::uint64_t v, Primitive p);
  static Value make_float(double v, Primitive p);
  static Value make_string(std::string v);
  static Value make_enum(std::int32_t v, const EnumDef* def);
  static Value make_struct(const StructDef* def, std::vector<Value> members);
  static Value make_list(std::vector<Value> elements);

 private:
  Kind kind_ = Kind::kInt;
  Primitive primitive_ = Primitive::kInt32;
  union {
    bool b;
    std::int64_t i;
    std::uint64_t u;
    double d;
  } scalar_{};
  std::string string_;
  const EnumDef* enum_def_ = nullptr;
  const StructDef* struct_def_ = nullptr;
  std::vector<Value> items_;
};

// Decodes one payload (with its encapsulation header) of type `root`.
// Throws CdrError on a malformed payload, e.g. "truncated at byte 12 reading
// member header.seq". Trailing padding bytes are allowed.
Value decode_cdr(const StructDef& root, const std::uint8_t* data, std::size_t size);

}  // namespace hyq::idl
