// CRC-32 (IEEE 802.3 / zlib) known vectors.
#include "hyq/mcap/crc32.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

std::uint32_t crc_of(const std::string& s) { return hyq::mcap::crc32(s.data(), s.size()); }

TEST(Crc32, KnownVectors) {
  EXPECT_EQ(crc_of(""), 0x00000000u);
  EXPECT_EQ(crc_of("a"), 0xE8B7BE43u);
  EXPECT_EQ(crc_of("abc"), 0x352441C2u);
  EXPECT_EQ(crc_of("123456789"), 0xCBF43926u);  // the standard check value
  EXPECT_EQ(crc_of("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  EXPECT_EQ(crc_of("message digest"), 0x20159D7Fu);
}

TEST(Crc32, BinaryVectors) {
  const std::vector<std::uint8_t> zeros(32, 0x00);
  EXPECT_EQ(hyq::mcap::crc32(zeros.data(), zeros.size()), 0x190A55ADu);
  const std::vector<std::uint8_t> ones(32, 0xFF);
  EXPECT_EQ(hyq::mcap::crc32(ones.data(), ones.size()), 0xFF6CAB0Bu);
  std::vector<std::uint8_t> ramp(32);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<std::uint8_t>(i);
  EXPECT_EQ(hyq::mcap::crc32(ramp.data(), ramp.size()), 0x91267E8Au);
}

TEST(Crc32, IncrementalEqualsOneShot) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += static_cast<char>(i * 7 + 3);
  for (std::size_t split : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{500}, text.size()}) {
    hyq::mcap::Crc32 crc;
    crc.update(text.data(), split);
    crc.update(text.data() + split, text.size() - split);
    EXPECT_EQ(crc.value(), crc_of(text)) << "split at " << split;
  }
  hyq::mcap::Crc32 crc;
  crc.update("123456789", 9);
  crc.reset();
  crc.update("123456789", 9);
  EXPECT_EQ(crc.value(), 0xCBF43926u);
}

}  // namespace
