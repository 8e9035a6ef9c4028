#pragma once
// Records and constants of the MCAP format (https://mcap.dev/spec, major
// version 0) shared by the Writer and the Reader.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyq::mcap {

// Leading and trailing magic: 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

// Record opcodes (spec "Records").
enum Opcode : std::uint8_t {
  kOpHeader = 0x01,
  kOpFooter = 0x02,
  kOpSchema = 0x03,
  kOpChannel = 0x04,
  kOpMessage = 0x05,
  kOpChunk = 0x06,
  kOpMessageIndex = 0x07,
  kOpChunkIndex = 0x08,
  kOpAttachment = 0x09,
  kOpAttachmentIndex = 0x0A,
  kOpStatistics = 0x0B,
  kOpMetadata = 0x0C,
  kOpMetadataIndex = 0x0D,
  kOpSummaryOffset = 0x0E,
  kOpDataEnd = 0x0F,
};

// Any I/O or format error. what() names the file concerned.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Header (op=0x01).
struct Header {
  std::string profile;
  std::string library;
};

// Schema (op=0x03). id 0 is reserved ("no schema").
struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;  // raw bytes; for "omgidl" the IDL text
};

// Channel (op=0x04).
struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

// Statistics (op=0x0B).
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;  // earliest log_time, 0 if no messages
  std::uint64_t message_end_time = 0;    // latest log_time, 0 if no messages
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// Chunk Index (op=0x08).
struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;                          // file offset of the Chunk record
  std::uint64_t chunk_length = 0;                                // whole record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel -> file offset
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

// Footer (op=0x02).
struct Footer {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

}  // namespace hyq::mcap
