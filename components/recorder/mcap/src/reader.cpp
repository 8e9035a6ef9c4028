#include "hyq/mcap/reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "hyq/mcap/crc32.hpp"
#include "records.hpp"
#include "serialization.hpp"

namespace hyq::mcap {

using detail::ByteReader;
using detail::FormatError;

namespace {

using namespace detail;  // records.hpp

constexpr std::uint64_t kFooterRecord = kRecordPrefix + 8 + 8 + 4;
constexpr std::uint64_t kFooterAndMagic = kFooterRecord + sizeof kMagic;
constexpr std::uint64_t kMinFileSize = sizeof kMagic + kRecordPrefix + 4 + 4 + kFooterAndMagic;

}  // namespace

// Messages of one chunk (or of the loose messages), sorted by log time.
struct Reader::Source {
  struct Ref {
    std::uint64_t log_time;
    std::uint64_t publish_time;
    std::uint32_t sequence;
    std::uint16_t channel_id;
    std::size_t data_offset;  // into bytes
    std::size_t data_size;
  };
  std::uint64_t file_offset = 0;  // breaks log-time ties: file order
  std::vector<std::uint8_t> bytes;
  std::vector<Ref> refs;
  std::size_t next = 0;
};

Reader::Reader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) fail(std::string("cannot open: ") + std::strerror(errno));
  try {
    if (fseeko(file_, 0, SEEK_END) != 0) fail(std::string("cannot seek: ") + std::strerror(errno));
    const off_t end = ftello(file_);
    if (end < 0) fail(std::string("cannot tell size: ") + std::strerror(errno));
    size_ = static_cast<std::uint64_t>(end);
    if (size_ < sizeof kMagic) fail("not an MCAP file: only " + std::to_string(size_) + " bytes");

    // Leading magic, then the Header record (op=0x01).
    std::vector<std::uint8_t> buf;
    read_at(0, sizeof kMagic, buf);
    if (std::memcmp(buf.data(), kMagic, sizeof kMagic) != 0) fail("not an MCAP file: bad leading magic");
    if (size_ < kMinFileSize)
      fail("truncated: " + std::to_string(size_) + " bytes is too small for a complete MCAP file");
    read_at(sizeof kMagic, kRecordPrefix, buf);
    ByteReader prefix(buf.data(), buf.size());
    const std::uint8_t op = prefix.u8();
    const std::uint64_t header_length = prefix.u64();
    if (op != kOpHeader) fail("malformed: the first record is " + opcode_name(op) + ", not Header");
    if (header_length > size_ - kFooterAndMagic - sizeof kMagic - kRecordPrefix)
      fail("truncated or malformed: Header record length " + std::to_string(header_length));
    header_end_ = sizeof kMagic + kRecordPrefix + header_length;
    read_at(sizeof kMagic + kRecordPrefix, header_length, buf);
    try {
      ByteReader h(buf.data(), buf.size());
      header_.profile = h.str();
      header_.library = h.str();
    } catch (const FormatError& e) {
      fail(std::string("malformed Header record: ") + e.what());
    }

    // Footer record (op=0x02) and trailing magic.
    const std::uint64_t footer_offset = size_ - kFooterAndMagic;
    std::vector<std::uint8_t> footer_bytes;
    read_at(footer_offset, kFooterAndMagic, footer_bytes);
    if (std::memcmp(footer_bytes.data() + kFooterRecord, kMagic, sizeof kMagic) != 0)
      fail("truncated: no trailing magic (the file was not closed, e.g. a killed recording)");
    ByteReader f(footer_bytes.data(), kFooterRecord);
    if (f.u8() != kOpFooter || f.u64() != 8 + 8 + 4) fail("malformed: no Footer record before the trailing magic");
    footer_.summary_start = f.u64();
    footer_.summary_offset_start = f.u64();
    footer_.summary_crc = f.u32();

    if (footer_.summary_start != 0) {
      if (footer_.summary_start < header_end_ || footer_.summary_start > footer_offset)
        fail("malformed Footer: summary_start " + std::to_string(footer_.summary_start) + " is outside the file");
      if (footer_.summary_offset_start != 0 &&
          (footer_.summary_offset_start < footer_.summary_start || footer_.summary_offset_start > footer_offset))
        fail("malformed Footer: summary_offset_start " + std::to_string(footer_.summary_offset_start) +
             " is outside the summary");
      std::vector<std::uint8_t> summary;
      read_at(footer_.summary_start, footer_offset - footer_.summary_start, summary);
      if (footer_.summary_crc != 0) {
        // summary_crc: summary (and summary offset) sections plus the Footer
        // up to and including summary_offset_start.
        Crc32 crc;
        crc.update(summary.data(), summary.size());
        crc.update(footer_bytes.data(), kRecordPrefix + 8 + 8);
        if (crc.value() != footer_.summary_crc)
          fail("corrupt: summary CRC mismatch (stored " + std::to_string(footer_.summary_crc) + ", computed " +
               std::to_string(crc.value()) + ")");
      }
      try {
        for_each_record(summary.data(), summary.size(), [&](std::uint8_t rop, ByteReader content, std::size_t) {
          switch (rop) {
            case kOpSchema:
              add_schema(parse_schema(content));
              break;
            case kOpChannel:
              add_channel(parse_channel(content));
              break;
            case kOpChunkIndex:
              chunk_indexes_.push_back(parse_chunk_index(content));
              break;
            case kOpStatistics:
              if (statistics_) throw FormatError("more than one Statistics record");
              statistics_ = parse_statistics(content);
              break;
            case kOpHeader:
            case kOpFooter:
            case kOpMessage:
            case kOpChunk:
            case kOpMessageIndex:
            case kOpDataEnd:
              throw FormatError(opcode_name(rop) + " record in the summary section");
            default:
              break;  // indexes of attachments/metadata, Summary Offsets, unknown
          }
        });
      } catch (const FormatError& e) {
        fail(std::string("malformed summary section: ") + e.what());
      }
    }
    // No index of the messages: find them by walking the data section.
    if (chunk_indexes_.empty()) scan_data_section(footer_offset);
  } catch (...) {
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
}

Reader::~Reader() {
  if (file_ != nullptr) std::fclose(file_);
}

void Reader::fail(const std::string& what) const { throw Error(path_ + ": " + what); }

void Reader::read_at(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) const {
  if (offset > size_ || size > size_ - offset)
    fail("truncated: bytes [" + std::to_string(offset) + ", " + std::to_string(offset + size) +
         ") are past the end of the file (" + std::to_string(size_) + " bytes)");
  out.resize(static_cast<std::size_t>(size));
  if (size == 0) return;
  if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
      std::fread(out.data(), 1, out.size(), file_) != out.size())
    fail("read error at offset " + std::to_string(offset) + ": " + std::strerror(errno));
}

void Reader::add_schema(Schema schema) {
  if (schema.id == 0) return;  // invalid, to be ignored (spec "Schema")
  schemas_.emplace(schema.id, std::move(schema));
}

void Reader::add_channel(Channel channel) { channels_.emplace(channel.id, std::move(channel)); }

const Channel* Reader::find_channel(std::string_view topic) const {
  for (const auto& [id, channel] : channels_)
    if (channel.topic == topic) return &channel;
  return nullptr;
}

const Schema* Reader::find_schema(std::uint16_t id) const {
  const auto it = schemas_.find(id);
  return it == schemas_.end() ? nullptr : &it->second;
}

void Reader::scan_data_section(std::uint64_t footer_offset) {
  std::vector<std::uint8_t> buf;
  std::uint64_t pos = header_end_;
  while (true) {
    if (pos + kRecordPrefix > footer_offset) fail("malformed: the data section has no DataEnd record");
    read_at(pos, kRecordPrefix, buf);
    ByteReader prefix(buf.data(), buf.size());
    const std::uint8_t op = prefix.u8();
    const std::uint64_t length = prefix.u64();
    if (length > footer_offset - pos - kRecordPrefix)
      fail("malformed: " + opcode_name(op) + " record at offset " + std::to_string(pos) +
           " runs past the data section");
    if (op == kOpDataEnd) return;
    try {
      switch (op) {
        case kOpSchema:
        case kOpChannel:
          read_at(pos + kRecordPrefix, length, buf);
          if (op == kOpSchema)
            add_schema(parse_schema(ByteReader(buf.data(), buf.size())));
          else
            add_channel(parse_channel(ByteReader(buf.data(), buf.size())));
          break;
        case kOpMessage:
          loose_messages_.push_back(pos);
          break;
        case kOpChunk: {
          // Index the chunk as a Chunk Index would and pick up its Schema and
          // Channel records.
          ChunkIndex index;
          index.chunk_start_offset = pos;
          index.chunk_length = kRecordPrefix + length;
          Source scratch;
          load_chunk(index, nullptr, scratch);
          ByteReader content(scratch.bytes.data() + kRecordPrefix, scratch.bytes.size() - kRecordPrefix);
          const ChunkFields chunk = parse_chunk(content);
          index.message_start_time = chunk.message_start_time;
          index.message_end_time = chunk.message_end_time;
          index.compression = chunk.compression;
          index.compressed_size = chunk.records_size;
          index.uncompressed_size = chunk.uncompressed_size;
          chunk_indexes_.push_back(std::move(index));
          break;
        }
        default:
          break;  // Message Index, Attachment, Metadata, unknown: not needed here
      }
    } catch (const FormatError& e) {
      fail("malformed " + opcode_name(op) + " record at offset " + std::to_string(pos) + ": " + e.what());
    }
    pos += kRecordPrefix + length;
  }
}

void Reader::load_chunk(const ChunkIndex& index, const std::set<std::uint16_t>* channel_ids, Source& out) {
  const std::string where = "chunk at offset " + std::to_string(index.chunk_start_offset);
  if (index.chunk_length < kRecordPrefix) fail("malformed Chunk Index: chunk_length too small for " + where);
  read_at(index.chunk_start_offset, index.chunk_length, out.bytes);
  out.file_offset = index.chunk_start_offset;
  out.refs.clear();
  out.next = 0;
  try {
    ByteReader r(out.bytes.data(), out.bytes.size());
    const std::uint8_t op = r.u8();
    const std::uint64_t length = r.u64();
    if (op != kOpChunk) fail(where + ": expected a Chunk record, found " + opcode_name(op));
    if (length != index.chunk_length - kRecordPrefix)
      fail(where + ": record length " + std::to_string(length) + " disagrees with the Chunk Index");
    const ChunkFields chunk = parse_chunk(r.sub(length));
    if (!chunk.compression.empty())
      fail(where + ": compression '" + chunk.compression + "' is not supported by this reader");
    if (chunk.uncompressed_size != chunk.records_size)
      fail(where + ": uncompressed_size " + std::to_string(chunk.uncompressed_size) + " but " +
           std::to_string(chunk.records_size) + " bytes of records");
    if (chunk.uncompressed_crc != 0) {
      const std::uint32_t crc = crc32(chunk.records, chunk.records_size);
      if (crc != chunk.uncompressed_crc)
        fail("corrupt: " + where + ": CRC mismatch (stored " + std::to_string(chunk.uncompressed_crc) + ", computed " +
             std::to_string(crc) + ")");
    }
    for_each_record(chunk.records, chunk.records_size, [&](std::uint8_t rop, ByteReader content, std::size_t) {
      switch (rop) {
        case kOpSchema:
          add_schema(parse_schema(content));
          break;
        case kOpChannel:
          add_channel(parse_channel(content));
          break;
        case kOpMessage: {
          const MessageFields m = parse_message(content);
          if (channel_ids != nullptr && channel_ids->count(m.channel_id) == 0) break;
          out.refs.push_back({m.log_time, m.publish_time, m.sequence, m.channel_id,
                              static_cast<std::size_t>(m.data - out.bytes.data()), m.size});
          break;
        }
        default:
          break;
      }
    });
  } catch (const FormatError& e) {
    fail("malformed " + where + ": " + e.what());
  }
  const auto by_time = [](const Source::Ref& a, const Source::Ref& b) { return a.log_time < b.log_time; };
  if (!std::is_sorted(out.refs.begin(), out.refs.end(), by_time))
    std::stable_sort(out.refs.begin(), out.refs.end(), by_time);
}

void Reader::read_messages(const std::function<void(const MessageView&)>& on_message,
                           const std::set<std::uint16_t>* channel_ids) {
  // Chunks by start time; a chunk is loaded once the next message to emit is
  // not earlier than its start, so overlapping chunks are merged correctly
  // while normally only one chunk is in memory.
  std::vector<const ChunkIndex*> pending;
  for (const ChunkIndex& c : chunk_indexes_) {
    if (channel_ids != nullptr && !c.message_index_offsets.empty()) {
      bool wanted = false;
      for (const auto& entry : c.message_index_offsets) wanted = wanted || channel_ids->count(entry.first) > 0;
      if (!wanted) continue;  // the chunk's Message Indexes show none of those channels
    }
    pending.push_back(&c);
  }
  std::stable_sort(pending.begin(), pending.end(), [](const ChunkIndex* a, const ChunkIndex* b) {
    return a->message_start_time != b->message_start_time ? a->message_start_time < b->message_start_time
                                                          : a->chunk_start_offset < b->chunk_start_offset;
  });

  std::vector<std::unique_ptr<Source>> active;
  if (!loose_messages_.empty()) {
    // Messages outside chunks (not written by hyq::mcap::Writer).
    auto loose = std::make_unique<Source>();
    loose->file_offset = loose_messages_.front();
    std::vector<std::uint8_t> record;
    for (const std::uint64_t offset : loose_messages_) {
      read_at(offset, kRecordPrefix, record);
      ByteReader prefix(record.data(), record.size());
      prefix.u8();
      const std::uint64_t length = prefix.u64();
      read_at(offset + kRecordPrefix, length, record);
      MessageFields m{};
      try {
        m = parse_message(ByteReader(record.data(), record.size()));
      } catch (const FormatError& e) {
        fail("malformed Message record at offset " + std::to_string(offset) + ": " + e.what());
      }
      if (channel_ids != nullptr && channel_ids->count(m.channel_id) == 0) continue;
      const std::size_t at = loose->bytes.size();
      loose->bytes.insert(loose->bytes.end(), m.data, m.data + m.size);
      loose->refs.push_back({m.log_time, m.publish_time, m.sequence, m.channel_id, at, m.size});
    }
    std::stable_sort(loose->refs.begin(), loose->refs.end(),
                     [](const Source::Ref& a, const Source::Ref& b) { return a.log_time < b.log_time; });
    if (!loose->refs.empty()) active.push_back(std::move(loose));
  }

  const auto earliest = [&]() -> std::size_t {  // index into active, or active.size()
    std::size_t best = active.size();
    for (std::size_t i = 0; i < active.size(); ++i) {
      const Source::Ref& r = active[i]->refs[active[i]->next];
      if (best == active.size()) {
        best = i;
        continue;
      }
      const Source::Ref& b = active[best]->refs[active[best]->next];
      if (r.log_time < b.log_time || (r.log_time == b.log_time && active[i]->file_offset < active[best]->file_offset))
        best = i;
    }
    return best;
  };

  std::size_t next_pending = 0;
  MessageView view;
  while (true) {
    std::size_t best = earliest();
    while (next_pending < pending.size() &&
           (best == active.size() ||
            pending[next_pending]->message_start_time <= active[best]->refs[active[best]->next].log_time)) {
      auto source = std::make_unique<Source>();
      load_chunk(*pending[next_pending++], channel_ids, *source);
      if (!source->refs.empty()) active.push_back(std::move(source));
      best = earliest();
    }
    if (best == active.size()) return;

    Source& s = *active[best];
    const Source::Ref& r = s.refs[s.next];
    const auto channel = channels_.find(r.channel_id);
    if (channel == channels_.end())
      fail("malformed: message on channel " + std::to_string(r.channel_id) + ", which has no Channel record");
    view.channel = &channel->second;
    view.schema = find_schema(channel->second.schema_id);
    view.sequence = r.sequence;
    view.log_time = r.log_time;
    view.publish_time = r.publish_time;
    view.data = s.bytes.data() + r.data_offset;
    view.size = r.data_size;
    on_message(view);
    if (++s.next == s.refs.size()) active.erase(active.begin() + static_cast<std::ptrdiff_t>(best));
  }
}

bool Reader::verify_data_section_crc() {
  // data_section_crc covers every byte before the Data End record, from the
  // leading magic on (as the reference implementations compute it).
  const std::uint64_t footer_offset = size_ - kFooterAndMagic;
  Crc32 crc;
  std::vector<std::uint8_t> buf;
  read_at(0, header_end_, buf);
  crc.update(buf.data(), buf.size());
  std::uint64_t pos = header_end_;
  while (true) {
    if (pos + kRecordPrefix > footer_offset) fail("malformed: the data section has no DataEnd record");
    read_at(pos, kRecordPrefix, buf);
    ByteReader prefix(buf.data(), buf.size());
    const std::uint8_t op = prefix.u8();
    const std::uint64_t length = prefix.u64();
    if (length > footer_offset - pos - kRecordPrefix)
      fail("malformed: " + opcode_name(op) + " record at offset " + std::to_string(pos) +
           " runs past the data section");
    if (op == kOpDataEnd) {
      read_at(pos + kRecordPrefix, length, buf);
      if (buf.size() < 4) fail("malformed DataEnd record at offset " + std::to_string(pos));
      const std::uint32_t stored = ByteReader(buf.data(), buf.size()).u32();
      if (stored == 0) return false;
      if (stored != crc.value())
        fail("corrupt: data section CRC mismatch (stored " + std::to_string(stored) + ", computed " +
             std::to_string(crc.value()) + ")");
      return true;
    }
    crc.update(buf.data(), buf.size());
    constexpr std::uint64_t kBlock = 1 << 20;
    for (std::uint64_t done = 0; done < length; done += kBlock) {
      read_at(pos + kRecordPrefix + done, std::min(kBlock, length - done), buf);
      crc.update(buf.data(), buf.size());
    }
    pos += kRecordPrefix + length;
  }
}

}  // namespace hyq::mcap
