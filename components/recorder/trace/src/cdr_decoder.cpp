#include <cstring>

#include "hyq/idl/cdr.hpp"

namespace hyq::idl {

// ---- Value ------------------------------------------------------------------

namespace {
[[noreturn]] void wrong_kind(const char* wanted) {
  throw std::logic_error(std::string("hyq::idl::Value: not ") + wanted);
}
}  // namespace

bool Value::as_bool() const {
  if (kind_ != Kind::kBool) wrong_kind("a boolean");
  return scalar_.b;
}

std::int64_t Value::as_int() const {
  if (kind_ == Kind::kInt) return scalar_.i;
  if (kind_ == Kind::kUInt && scalar_.u <= static_cast<std::uint64_t>(INT64_MAX))
    return static_cast<std::int64_t>(scalar_.u);
  wrong_kind("an integer fitting int64");
}

std::uint64_t Value::as_uint() const {
  if (kind_ == Kind::kUInt) return scalar_.u;
  if (kind_ == Kind::kInt && scalar_.i >= 0) return static_cast<std::uint64_t>(scalar_.i);
  wrong_kind("an integer fitting uint64");
}

double Value::as_double() const {
  switch (kind_) {
    case Kind::kFloat:
      return scalar_.d;
    case Kind::kInt:
      return static_cast<double>(scalar_.i);
    case Kind::kUInt:
      return static_cast<double>(scalar_.u);
    default:
      wrong_kind("a number");
  }
}

const std::string& Value::as_string() const {
  if (kind_ != Kind::kString) wrong_kind("a string");
  return string_;
}

std::int32_t Value::enum_value() const {
  if (kind_ != Kind::kEnum) wrong_kind("an enum");
  return static_cast<std::int32_t>(scalar_.i);
}

std::string_view Value::enum_name() const {
  const char* name = enum_def_ ? enum_def_->name_of(enum_value()) : nullptr;
  return name ? name : "";
}

const Value& Value::operator[](std::string_view member) const {
  if (kind_ != Kind::kStruct) wrong_kind("a struct");
  for (std::size_t i = 0; i < struct_def_->members.size() && i < items_.size(); ++i)
    if (struct_def_->members[i].name == member) return items_[i];
  throw std::out_of_range("hyq::idl::Value: " + struct_def_->name + " has no member " + std::string(member));
}

const Value& Value::operator[](std::size_t index) const {
  if (index >= items_.size())
    throw std::out_of_range("hyq::idl::Value: index " + std::to_string(index) + " out of range (size " +
                            std::to_string(items_.size()) + ")");
  return items_[index];
}

Value Value::make_bool(bool v) {
  Value out;
  out.kind_ = Kind::kBool;
  out.primitive_ = Primitive::kBool;
  out.scalar_.b = v;
  return out;
}

Value Value::make_int(std::int64_t v, Primitive p) {
  Value out;
  out.kind_ = Kind::kInt;
  out.primitive_ = p;
  out.scalar_.i = v;
  return out;
}

Value Value::make_uint(std::uint64_t v, Primitive p) {
  Value out;
  out.kind_ = Kind::kUInt;
  out.primitive_ = p;
  out.scalar_.u = v;
  return out;
}

Value Value::make_float(double v, Primitive p) {
  Value out;
  out.kind_ = Kind::kFloat;
  out.primitive_ = p;
  out.scalar_.d = v;
  return out;
}

Value Value::make_string(std::string v) {
  Value out;
  out.kind_ = Kind::kString;
  out.string_ = std::move(v);
  return out;
}

Value Value::make_enum(std::int32_t v, const EnumDef* def) {
  Value out;
  out.kind_ = Kind::kEnum;
  out.scalar_.i = v;
  out.enum_def_ = def;
  return out;
}

Value Value::make_struct(const StructDef* def, std::vector<Value> members) {
  Value out;
  out.kind_ = Kind::kStruct;
  out.struct_def_ = def;
  out.items_ = std::move(members);
  return out;
}

Value Value::make_list(std::vector<Value> elements) {
  Value out;
  out.kind_ = Kind::kList;
  out.items_ = std::move(elements);
  return out;
}

// ---- decoder ----------------------------------------------------------------

namespace {

class Decoder {
 public:
  Decoder(const std::uint8_t* data, std::size_t size) {
    // Encapsulation header: representation identifier (2 bytes, big endian
    // on the wire) and options (2 bytes).
    if (size < 4) throw CdrError("payload of " + std::to_string(size) + " bytes has no encapsulation header");
    if (data[0] != 0x00 || (data[1] != 0x00 && data[1] != 0x01)) {
      char id[16];
      std::snprintf(id, sizeof id, "0x%02x%02x", data[0], data[1]);
      throw CdrError(std::string("unsupported encapsulation ") + id +
                     " (only plain CDR: 0x0000 big endian, 0x0001 little endian)");
    }
    swap_ = (data[1] == 0x01) != host_little_endian();
    base_ = data + 4;  // alignment origin
    size_ = size - 4;
  }

  Value decode(const Type& type) {
    switch (type.kind) {
      case Type::Kind::kPrimitive:
        return primitive(type.primitive);
      case Type::Kind::kString:
        return Value::make_string(string());
      case Type::Kind::kEnum:
        return Value::make_enum(static_cast<std::int32_t>(u32()), type.enum_def);
      case Type::Kind::kStruct:
        return structure(*type.struct_def);
      case Type::Kind::kArray: {
        std::vector<Value> items;
        items.reserve(type.size);
        for (std::uint32_t i = 0; i < type.size; ++i) {
          path_.push_back({nullptr, i});
          items.push_back(decode(*type.element));
          path_.pop_back();
        }
        return Value::make_list(std::move(items));
      }
      case Type::Kind::kSequence: {
        const std::uint32_t count = u32();
        if (type.size != 0 && count > type.size)
          fail("sequence length " + std::to_string(count) + " exceeds its bound " + std::to_string(type.size));
        if (count > size_ - pos_) fail("sequence length " + std::to_string(count) + " exceeds the payload");
        std::vector<Value> items;
        items.reserve(count);
        for (std::uint32_t i = 0; i < count; ++i) {
          path_.push_back({nullptr, i});
          items.push_back(decode(*type.element));
          path_.pop_back();
        }
        return Value::make_list(std::move(items));
      }
    }
    fail("unknown type");
  }

  Value structure(const StructDef& def) {
    if (!def.defined) fail("struct " + def.name + " is declared but not defined");
    std::vector<Value> members;
    members.reserve(def.members.size());
    for (const Member& m : def.members) {
      path_.push_back({m.name.c_str(), 0});
      members.push_back(decode(m.type));
      path_.pop_back();
    }
    return Value::make_struct(&def, std::move(members));
  }

 private:
  struct PathElement {
    const char* member;  // nullptr: an element index
    std::uint32_t index;
  };

  static bool host_little_endian() {
    const std::uint16_t one = 1;
    std::uint8_t first;
    std::memcpy(&first, &one, 1);
    return first == 1;
  }

  [[noreturn]] void fail(const std::string& what) const {
    std::string path;
    for (const PathElement& e : path_) {
      if (e.member) {
        if (!path.empty()) path += '.';
        path += e.member;
      } else {
        path += "[" + std::to_string(e.index) + "]";
      }
    }
    throw CdrError(what + " at byte " + std::to_string(pos_ + 4) + (path.empty() ? "" : " (member " + path + ")"));
  }

  // Aligns to n relative to the origin, then returns n bytes in host order.
  const std::uint8_t* take(std::size_t n, std::size_t alignment) {
    const std::size_t aligned = (pos_ + alignment - 1) / alignment * alignment;
    if (aligned > size_ || n > size_ - aligned) fail("truncated payload");
    pos_ = aligned + n;
    return base_ + aligned;
  }

  template <class T>
  T read() {
    const std::uint8_t* p = take(sizeof(T), sizeof(T));
    std::uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, p, sizeof(T));
    if (swap_)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    return v;
  }
  std::uint32_t u32() { return read<std::uint32_t>(); }

  std::string string() {
    const std::uint32_t length = u32();  // including the NUL
    if (length == 0) return {};          // tolerated: some writers send 0 for ""
    const auto* p = reinterpret_cast<const char*>(take(length, 1));
    std::size_t n = length;
    if (p[n - 1] == '\0') --n;
    return std::string(p, n);
  }

  Value primitive(Primitive p) {
    switch (p) {
      case Primitive::kBool:
        return Value::make_bool(read<std::uint8_t>() != 0);
      case Primitive::kOctet:
        return Value::make_uint(read<std::uint8_t>(), p);
      case Primitive::kChar:
        return Value::make_int(read<char>(), p);
      case Primitive::kInt8:
        return Value::make_int(read<std::int8_t>(), p);
      case Primitive::kInt16:
        return Value::make_int(read<std::int16_t>(), p);
      case Primitive::kUInt16:
        return Value::make_uint(read<std::uint16_t>(), p);
      case Primitive::kInt32:
        return Value::make_int(read<std::int32_t>(), p);
      case Primitive::kUInt32:
        return Value::make_uint(read<std::uint32_t>(), p);
      case Primitive::kInt64:
        return Value::make_int(read<std::int64_t>(), p);
      case Primitive::kUInt64:
        return Value::make_uint(read<std::uint64_t>(), p);
      case Primitive::kFloat32:
        return Value::make_float(read<float>(), p);
      case Primitive::kFloat64:
        return Value::make_float(read<double>(), p);
    }
    fail("unknown primitive");
  }

  const std::uint8_t* base_ = nullptr;
  std::size_t size_ = 0;
  std::size_t pos_ = 0;
  bool swap_ = false;
  std::vector<PathElement> path_;
};

}  // namespace

Value decode_cdr(const StructDef& root, const std::uint8_t* data, std::size_t size) {
  Decoder decoder(data, size);
  return decoder.structure(root);
}

}  // namespace hyq::idl
