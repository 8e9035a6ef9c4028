#pragma once
// The MCAP records (https://mcap.dev/spec) as the reader and the recovery
// parse them: the record framing, each record's fields in the spec's order.
// Internal to hyq_mcap.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "hyq/mcap/types.hpp"
#include "serialization.hpp"

namespace hyq::mcap::detail {

constexpr std::uint64_t kRecordPrefix = 1 + 8;  // opcode + uint64 content length

inline std::string opcode_name(std::uint8_t op) {
  switch (op) {
    case kOpHeader:
      return "Header";
    case kOpFooter:
      return "Footer";
    case kOpSchema:
      return "Schema";
    case kOpChannel:
      return "Channel";
    case kOpMessage:
      return "Message";
    case kOpChunk:
      return "Chunk";
    case kOpMessageIndex:
      return "MessageIndex";
    case kOpChunkIndex:
      return "ChunkIndex";
    case kOpAttachment:
      return "Attachment";
    case kOpAttachmentIndex:
      return "AttachmentIndex";
    case kOpStatistics:
      return "Statistics";
    case kOpMetadata:
      return "Metadata";
    case kOpMetadataIndex:
      return "MetadataIndex";
    case kOpSummaryOffset:
      return "SummaryOffset";
    case kOpDataEnd:
      return "DataEnd";
    default: {
      char buf[16];
      std::snprintf(buf, sizeof buf, "opcode 0x%02X", op);
      return buf;
    }
  }
}

// Calls f(opcode, content, offset of the record within [data, data+size)) for
// each <opcode><uint64 length><content> record of a byte range.
template <class F>
void for_each_record(const std::uint8_t* data, std::size_t size, F&& f) {
  ByteReader r(data, size);
  while (r.remaining() > 0) {
    const std::size_t at = static_cast<std::size_t>(r.pos() - data);
    if (r.remaining() < kRecordPrefix) throw FormatError("incomplete record prefix at offset " + std::to_string(at));
    const std::uint8_t op = r.u8();
    const std::uint64_t length = r.u64();
    if (length > r.remaining())
      throw FormatError(opcode_name(op) + " record at offset " + std::to_string(at) + " runs past the end");
    f(op, r.sub(length), at);
  }
}

inline std::map<std::string, std::string> parse_string_map(ByteReader& r) {
  ByteReader m = r.sub(r.u32());
  std::map<std::string, std::string> out;
  while (m.remaining() > 0) {
    std::string key = m.str();
    out[std::move(key)] = m.str();
  }
  return out;
}

inline std::map<std::uint16_t, std::uint64_t> parse_u16_u64_map(ByteReader& r) {
  ByteReader m = r.sub(r.u32());
  std::map<std::uint16_t, std::uint64_t> out;
  while (m.remaining() > 0) {
    const std::uint16_t key = m.u16();
    out[key] = m.u64();
  }
  return out;
}

// Field order of each record as in the spec. Records may be extended with
// new trailing fields: bytes left after the known fields are ignored.

inline Schema parse_schema(ByteReader r) {  // op=0x03
  Schema s;
  s.id = r.u16();
  s.name = r.str();
  s.encoding = r.str();
  s.data = r.str();  // uint32 length-prefixed bytes
  return s;
}

inline Channel parse_channel(ByteReader r) {  // op=0x04
  Channel c;
  c.id = r.u16();
  c.schema_id = r.u16();
  c.topic = r.str();
  c.message_encoding = r.str();
  c.metadata = parse_string_map(r);
  return c;
}

inline Statistics parse_statistics(ByteReader r) {  // op=0x0B
  Statistics s;
  s.message_count = r.u64();
  s.schema_count = r.u16();
  s.channel_count = r.u32();
  s.attachment_count = r.u32();
  s.metadata_count = r.u32();
  s.chunk_count = r.u32();
  s.message_start_time = r.u64();
  s.message_end_time = r.u64();
  s.channel_message_counts = parse_u16_u64_map(r);
  return s;
}

inline ChunkIndex parse_chunk_index(ByteReader r) {  // op=0x08
  ChunkIndex c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.chunk_start_offset = r.u64();
  c.chunk_length = r.u64();
  c.message_index_offsets = parse_u16_u64_map(r);
  c.message_index_length = r.u64();
  c.compression = r.str();
  c.compressed_size = r.u64();
  c.uncompressed_size = r.u64();
  return c;
}

// The fixed part of a Message record (op=0x05); data is the rest.
struct MessageFields {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::uint64_t publish_time;
  const std::uint8_t* data;
  std::size_t size;
};

inline MessageFields parse_message(ByteReader r) {
  MessageFields m{};
  m.channel_id = r.u16();
  m.sequence = r.u32();
  m.log_time = r.u64();
  m.publish_time = r.u64();
  m.size = r.remaining();
  m.data = r.take(m.size);
  return m;
}

// A Chunk record's content (op=0x06): header fields and its records.
struct ChunkFields {
  std::uint64_t message_start_time;
  std::uint64_t message_end_time;
  std::uint64_t uncompressed_size;
  std::uint32_t uncompressed_crc;
  std::string compression;
  const std::uint8_t* records;
  std::size_t records_size;
};

inline ChunkFields parse_chunk(ByteReader r) {
  ChunkFields c{};
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.uncompressed_size = r.u64();
  c.uncompressed_crc = r.u32();
  c.compression = r.str();
  const std::uint64_t n = r.u64();
  c.records = r.take(n);
  c.records_size = static_cast<std::size_t>(n);
  return c;
}

}  // namespace hyq::mcap::detail
