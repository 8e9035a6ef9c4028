#pragma once
// CRC-32 as used by MCAP (chunk uncompressed_crc, DataEnd data_section_crc,
// Footer summary_crc): the IEEE 802.3 / zlib CRC, reflected polynomial
// 0xEDB88320, initial value 0xFFFFFFFF, final XOR 0xFFFFFFFF.
// crc32("123456789") == 0xCBF43926.
#include <cstddef>
#include <cstdint>

namespace hyq::mcap {

// Incremental CRC-32: update() any number of times, value() at any point.
class Crc32 {
 public:
  void update(const void* data, std::size_t size);
  std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }
  void reset() { state_ = 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

// One-shot CRC-32 of a buffer.
std::uint32_t crc32(const void* data, std::size_t size);

}  // namespace hyq::mcap
