#include <cinttypes>
#include <cstdio>

#include "hyq/idl/csv.hpp"

namespace hyq::idl {
namespace {

// Number of columns a value of `type` occupies.
std::size_t width(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kStruct: {
      std::size_t n = 0;
      for (const Member& m : type.struct_def->members) n += width(m.type);
      return n;
    }
    case Type::Kind::kArray:
      return type.size * width(*type.element);
    case Type::Kind::kSequence:
      return type.size == 0 ? 1 : 1 + type.size * width(*type.element);
    default:
      return 1;
  }
}

std::string join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

void add_columns(const Type& type, const std::string& name, std::vector<std::string>& out) {
  switch (type.kind) {
    case Type::Kind::kStruct:
      for (const Member& m : type.struct_def->members) add_columns(m.type, join(name, m.name), out);
      return;
    case Type::Kind::kArray:
      for (std::uint32_t i = 0; i < type.size; ++i)
        add_columns(*type.element, name + "[" + std::to_string(i) + "]", out);
      return;
    case Type::Kind::kSequence:
      if (type.size == 0) {
        out.push_back(name);
        return;
      }
      out.push_back(name + ".size");
      for (std::uint32_t i = 0; i < type.size; ++i)
        add_columns(*type.element, name + "[" + std::to_string(i) + "]", out);
      return;
    default:
      out.push_back(name);
      return;
  }
}

// Every leaf of a value, ';'-joined (unbounded sequences).
void append_leaves(const Value& value, std::string& out) {
  if (value.kind() == Value::Kind::kStruct || value.kind() == Value::Kind::kList) {
    for (const Value& item : value.items()) append_leaves(item, out);
    return;
  }
  if (!out.empty()) out += ';';
  out += format_scalar(value);
}

void add_cells(const Type& type, const Value& value, std::vector<std::string>& cells) {
  switch (type.kind) {
    case Type::Kind::kStruct: {
      const auto& members = type.struct_def->members;
      for (std::size_t i = 0; i < members.size(); ++i) add_cells(members[i].type, value.items()[i], cells);
      return;
    }
    case Type::Kind::kArray:
      for (const Value& item : value.items()) add_cells(*type.element, item, cells);
      return;
    case Type::Kind::kSequence: {
      if (type.size == 0) {
        std::string joined;
        for (const Value& item : value.items()) append_leaves(item, joined);
        cells.push_back(std::move(joined));
        return;
      }
      cells.push_back(std::to_string(value.size()));
      for (const Value& item : value.items()) add_cells(*type.element, item, cells);
      const std::size_t empty = (type.size - value.size()) * width(*type.element);
      cells.insert(cells.end(), empty, std::string());
      return;
    }
    default:
      cells.push_back(format_scalar(value));
      return;
  }
}

}  // namespace

CsvLayout::CsvLayout(const StructDef& root) : root_(root) {
  for (const Member& m : root.members) add_columns(m.type, m.name, columns_);
}

void CsvLayout::row(const Value& message, std::vector<std::string>& cells) const {
  cells.clear();
  cells.reserve(columns_.size());
  const auto& members = root_.members;
  for (std::size_t i = 0; i < members.size(); ++i) add_cells(members[i].type, message.items().at(i), cells);
}

std::string format_scalar(const Value& value) {
  char buf[64];
  switch (value.kind()) {
    case Value::Kind::kBool:
      return value.as_bool() ? "1" : "0";
    case Value::Kind::kInt:
      if (value.primitive() == Primitive::kChar)
        return value.as_int() == 0 ? std::string() : std::string(1, static_cast<char>(value.as_int()));
      std::snprintf(buf, sizeof buf, "%" PRId64, value.as_int());
      return buf;
    case Value::Kind::kUInt:
      std::snprintf(buf, sizeof buf, "%" PRIu64, value.as_uint());
      return buf;
    case Value::Kind::kFloat:
      std::snprintf(buf, sizeof buf, value.primitive() == Primitive::kFloat32 ? "%.9g" : "%.17g", value.as_double());
      return buf;
    case Value::Kind::kString:
      return value.as_string();
    case Value::Kind::kEnum: {
      const std::string_view name = value.enum_name();
      return name.empty() ? std::to_string(value.enum_value()) : std::string(name);
    }
    default:
      return "";
  }
}

std::string csv_escape(std::string_view cell) {
  if (cell.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(cell);
  std::string out = "\"";
  for (const char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace hyq::idl
