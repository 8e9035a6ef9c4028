#pragma once
// Flattening of a struct type into CSV columns, and of decoded values into
// the cells of one row.
//
// Column names:
//  - nested struct members joined with '.':      header.stamp_ns
//  - array elements as name[i] (also [i][j]):    q[0] ... q[11]
//  - bounded sequence<T, N>: a name.size column, then N element slots
//    name[0] ... name[N-1] (flattened like arrays); slots past the actual
//    length are left empty:                      counters.size, counters[0].name, ...
//  - unbounded sequence<T>: a single column; every leaf value of every
//    element, in order, joined with ';'.
// Cell values:
//  - boolean 0/1; integers in decimal; octet/uint8/int8 as numbers;
//  - char as the character; strings as they are;
//  - float with "%.9g", double with "%.17g" (both round-trip exactly);
//  - enums as their enumerator name (the number if it has none).
// Cells are quoted as RFC 4180 requires (comma, quote, CR or LF inside).
#include <string>
#include <string_view>
#include <vector>

#include "hyq/idl/cdr.hpp"
#include "hyq/idl/idl.hpp"

namespace hyq::idl {

class CsvLayout {
 public:
  explicit CsvLayout(const StructDef& root);

  const std::vector<std::string>& columns() const { return columns_; }

  // Replaces `cells` with the cells of `message` (a value of the root type),
  // one per column, unquoted.
  void row(const Value& message, std::vector<std::string>& cells) const;

 private:
  const StructDef& root_;
  std::vector<std::string> columns_;
};

// One scalar cell as described above (booleans, numbers, strings, enums).
std::string format_scalar(const Value& value);

// RFC 4180 quoting of a cell.
std::string csv_escape(std::string_view cell);

}  // namespace hyq::idl
