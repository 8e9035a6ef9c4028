#include "hyq/mcap/recover.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <vector>

#include "hyq/mcap/crc32.hpp"
#include "hyq/mcap/writer.hpp"
#include "records.hpp"

namespace hyq::mcap {

using namespace detail;  // records.hpp

namespace {

// The schemas and channels seen so far, by their ids in the damaged file,
// and the ids the new file gives them.
class Remap {
 public:
  explicit Remap(Writer& out) : out_(out) {}
  void schema(const Schema& s) { schemas_.emplace(s.id, s); }
  void channel(const Channel& c) { channels_.emplace(c.id, c); }
  // The new file's channel of a message on `id`; 0 if its Channel record was lost.
  std::uint16_t channel_for(std::uint16_t id) {
    const auto done = written_.find(id);
    if (done != written_.end()) return done->second;
    const auto c = channels_.find(id);
    if (c == channels_.end()) return 0;
    std::uint16_t schema_id = 0;
    const auto s = schemas_.find(c->second.schema_id);
    if (s != schemas_.end()) schema_id = out_.add_schema(s->second.name, s->second.encoding, s->second.data);
    const std::uint16_t new_id =
        out_.add_channel(c->second.topic, c->second.message_encoding, schema_id, c->second.metadata);
    written_.emplace(id, new_id);
    return new_id;
  }
  std::size_t channels_written() const { return written_.size(); }

 private:
  Writer& out_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::uint16_t> written_;
};

class Recovery {
 public:
  Recovery(Writer& out, RecoveryReport& report) : remap_(out), out_(out), report_(report) {}

  // One record of the data section or of a chunk; throws FormatError if it is damaged.
  void record(std::uint8_t op, ByteReader content) {
    switch (op) {
      case kOpSchema:
        remap_.schema(parse_schema(content));
        break;
      case kOpChannel:
        remap_.channel(parse_channel(content));
        break;
      case kOpMessage:
        message(parse_message(content));
        break;
      default:
        break;  // indexes, attachments, metadata: rebuilt or not needed
    }
  }

  // A whole Chunk record's content; throws FormatError if it is damaged.
  void chunk(ByteReader content) {
    const ChunkFields c = parse_chunk(content);
    if (!c.compression.empty()) throw FormatError("compression '" + c.compression + "' is not supported");
    if (c.uncompressed_size != c.records_size) throw FormatError("uncompressed_size disagrees with its records");
    if (c.uncompressed_crc != 0 && crc32(c.records, c.records_size) != c.uncompressed_crc)
      throw FormatError("CRC mismatch");
    // parse first, write after: a chunk counts whole or not at all
    std::vector<std::pair<std::uint8_t, ByteReader>> records;
    for_each_record(c.records, c.records_size,
                    [&](std::uint8_t op, ByteReader r, std::size_t) { records.emplace_back(op, r); });
    for (auto& [op, r] : records) record(op, r);
    ++report_.chunks;
  }

  std::size_t channels() const { return remap_.channels_written(); }

 private:
  void message(const MessageFields& m) {
    const std::uint16_t channel = remap_.channel_for(m.channel_id);
    if (channel == 0) {
      ++report_.messages_without_channel;
      return;
    }
    out_.write(channel, m.sequence, m.log_time, m.publish_time, m.data, m.size);
    if (report_.messages == 0 || m.log_time < report_.first_log_time) report_.first_log_time = m.log_time;
    if (m.log_time > report_.last_log_time) report_.last_log_time = m.log_time;
    ++report_.messages;
  }

  Remap remap_;
  Writer& out_;
  RecoveryReport& report_;
};

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open: " + std::strerror(errno));
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

RecoveryReport recover(const std::string& path, const std::string& out_path) {
  const std::vector<std::uint8_t> bytes = read_file(path);
  RecoveryReport report;
  report.file_size = bytes.size();
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw Error(path + ": not an MCAP file: bad leading magic");
  std::uint64_t pos = sizeof kMagic;
  Header header;
  try {
    ByteReader r(bytes.data() + pos, bytes.size() - pos);
    if (r.u8() != kOpHeader) throw FormatError("the first record is not a Header");
    ByteReader content = r.sub(r.u64());
    header.profile = content.str();
    header.library = content.str();
    pos = static_cast<std::uint64_t>(r.pos() - bytes.data());
  } catch (const FormatError& e) {
    throw Error(path + ": not an MCAP file: no complete Header record (" + e.what() + ")");
  }

  Writer out;
  out.open(out_path, header.profile, header.library);
  Recovery recovery(out, report);
  while (true) {
    report.bytes_used = pos;
    if (pos == bytes.size()) {
      report.stopped_at = "the end of the file, before the data section's Data End record";
      break;
    }
    if (bytes.size() - pos < kRecordPrefix) {
      report.stopped_at = "an incomplete record at offset " + std::to_string(pos);
      break;
    }
    ByteReader r(bytes.data() + pos, bytes.size() - pos);
    const std::uint8_t op = r.u8();
    const std::uint64_t length = r.u64();
    if (length > r.remaining()) {
      report.stopped_at = "an incomplete " + opcode_name(op) + " record at offset " + std::to_string(pos);
      break;
    }
    if (op == kOpDataEnd || op == kOpFooter) {
      report.complete = true;
      report.bytes_used = report.file_size;
      break;
    }
    try {
      if (op == kOpChunk)
        recovery.chunk(r.sub(length));
      else
        recovery.record(op, r.sub(length));
    } catch (const FormatError& e) {
      report.stopped_at =
          "a damaged " + opcode_name(op) + " record at offset " + std::to_string(pos) + " (" + e.what() + ")";
      break;
    }
    pos += kRecordPrefix + length;
  }
  report.channels = recovery.channels();
  out.close();
  return report;
}

}  // namespace hyq::mcap
