#pragma once
// Little-endian primitives of the MCAP "Serialization" section: fixed-width
// integers, String (uint32 length + UTF-8), Bytes, Map (uint32 byte length +
// key/value pairs). Internal to hyq_mcap.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hyq::mcap::detail {

// Appends to a byte buffer. Never shrinks it, so a reserved buffer that is
// clear()ed and refilled does not allocate again.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& buf) : buf_(buf) {}

  void u8(std::uint8_t v) { buf_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    buf_.insert(buf_.end(), p, p + size);
  }
  void str(std::string_view s) {  // String: uint32 byte length, bytes
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }

  // <opcode><uint64 content length><content>: begin_record() writes the
  // opcode and a placeholder length, end_record() fills the length in.
  std::size_t begin_record(std::uint8_t opcode) {
    const std::size_t start = buf_.size();
    u8(opcode);
    u64(0);
    return start;
  }
  void end_record(std::size_t start) { patch_u64(start + 1, buf_.size() - start - 9); }

  // Map/Array: uint32 byte length, then the entries.
  std::size_t begin_u32_length() {
    const std::size_t at = buf_.size();
    u32(0);
    return at;
  }
  void end_u32_length(std::size_t at) {
    const auto n = static_cast<std::uint32_t>(buf_.size() - at - 4);
    for (int i = 0; i < 4; ++i) buf_[at + i] = static_cast<std::uint8_t>(n >> (8 * i));
  }

  void patch_u64(std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) buf_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }

 private:
  void le(std::uint64_t v, int n) {
    std::uint8_t b[8];
    for (int i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(v >> (8 * i));
    buf_.insert(buf_.end(), b, b + n);
  }

  std::vector<std::uint8_t>& buf_;
};

// Thrown by ByteReader on a field running past its record; the Reader adds
// the file name and offset.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bounds-checked reads from a byte range.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const std::uint8_t* pos() const { return p_; }

  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    const std::uint32_t n = u32();
    need(n);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  // Returns a pointer to the next n bytes and skips them.
  const std::uint8_t* take(std::uint64_t n) {
    need(n);
    const std::uint8_t* at = p_;
    p_ += n;
    return at;
  }
  // A nested range of n bytes (the content of a Map or Array).
  ByteReader sub(std::uint64_t n) { return ByteReader(take(n), static_cast<std::size_t>(n)); }

 private:
  void need(std::uint64_t n) const {
    if (n > remaining()) throw FormatError("field runs past the end of its record");
  }
  std::uint64_t le(int n) {
    need(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[i]) << (8 * i);
    p_ += n;
    return v;
  }

  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace hyq::mcap::detail
