#include "hyq/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "serialization.hpp"

namespace hyq::mcap {

using detail::ByteWriter;

namespace {

std::string errno_text() { return std::strerror(errno); }

// Makes a completed rename durable: fsync() the directory holding `path`.
void sync_parent_dir(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the file itself is already synced
  (void)::fsync(fd);
  (void)::close(fd);
}

}  // namespace

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; PATH.part is left behind on failure.
  }
}

void Writer::require_open(const char* what) const {
  if (file_ == nullptr) throw std::logic_error(std::string("hyq::mcap::Writer::") + what + ": no file open");
  if (failed_) throw Error(part_path_ + ": " + what + ": the writer failed earlier");
}

void Writer::reset() {
  path_.clear();
  part_path_.clear();
  file_ = nullptr;
  failed_ = false;
  offset_ = 0;
  in_summary_ = false;
  data_crc_.reset();
  summary_crc_.reset();
  schemas_.clear();
  schema_in_chunk_.clear();
  channels_.clear();
  chunk_.clear();
  chunk_start_time_ = chunk_end_time_ = 0;
  chunk_messages_ = 0;
  chunk_channels_.clear();
  scratch_.clear();
  chunk_indexes_.clear();
  stats_ = Statistics{};
}

void Writer::open(const std::string& path, const std::string& profile, const std::string& library) {
  if (file_ != nullptr) throw std::logic_error("hyq::mcap::Writer::open: " + path_ + " is still open");
  if (path.empty()) throw std::invalid_argument("hyq::mcap::Writer::open: empty path");
  reset();
  path_ = path;
  part_path_ = path + ".part";
  file_ = std::fopen(part_path_.c_str(), "wb");
  if (file_ == nullptr) {
    const std::string why = errno_text();
    const std::string part = part_path_;
    reset();
    throw Error(part + ": cannot create: " + why);
  }
  chunk_.reserve(options_.chunk_size + 64 * 1024);
  scratch_.reserve(64 * 1024);

  // Magic, then Header (op=0x01): profile, library.
  write_out(kMagic, sizeof kMagic);
  ByteWriter w(scratch_);
  const std::size_t rec = w.begin_record(kOpHeader);
  w.str(profile);
  w.str(library);
  w.end_record(rec);
  write_out(scratch_.data(), scratch_.size());
  scratch_.clear();
}

// Schema (op=0x03): id, name, encoding, uint32 length-prefixed data.
void Writer::append_schema_record(const Schema& schema) {
  ByteWriter w(chunk_);
  const std::size_t rec = w.begin_record(kOpSchema);
  w.u16(schema.id);
  w.str(schema.name);
  w.str(schema.encoding);
  w.str(schema.data);
  w.end_record(rec);
}

// Channel (op=0x04): id, schema_id, topic, message_encoding, metadata map.
void Writer::append_channel_record(const Channel& channel) {
  ByteWriter w(chunk_);
  const std::size_t rec = w.begin_record(kOpChannel);
  w.u16(channel.id);
  w.u16(channel.schema_id);
  w.str(channel.topic);
  w.str(channel.message_encoding);
  const std::size_t map = w.begin_u32_length();
  for (const auto& [key, value] : channel.metadata) {
    w.str(key);
    w.str(value);
  }
  w.end_u32_length(map);
  w.end_record(rec);
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  require_open("add_schema");
  for (const Schema& s : schemas_)
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  if (schemas_.size() >= 0xFFFF) throw std::length_error("hyq::mcap::Writer::add_schema: too many schemas");
  Schema schema;
  schema.id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schema.name = name;
  schema.encoding = encoding;
  schema.data = data;
  schemas_.push_back(std::move(schema));
  schema_in_chunk_.push_back(true);
  append_schema_record(schemas_.back());  // into the data section, via the current chunk
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::string_view topic, std::string_view message_encoding, std::uint16_t schema_id,
                                  const std::map<std::string, std::string>& metadata) {
  require_open("add_channel");
  if (schema_id > schemas_.size())
    throw std::invalid_argument("hyq::mcap::Writer::add_channel: unknown schema id " + std::to_string(schema_id) +
                                " for topic " + std::string(topic));
  if (channels_.size() >= 0xFFFF) throw std::length_error("hyq::mcap::Writer::add_channel: too many channels");
  ChannelState state;
  state.channel.id = static_cast<std::uint16_t>(channels_.size() + 1);
  state.channel.schema_id = schema_id;
  state.channel.topic = topic;
  state.channel.message_encoding = message_encoding;
  state.channel.metadata = metadata;
  state.index.reserve(1024);
  channels_.push_back(std::move(state));
  chunk_channels_.reserve(channels_.size());
  ensure_in_chunk(channels_.back());
  return channels_.back().channel.id;
}

// Every chunk carries the Schema and Channel records its messages need.
void Writer::ensure_in_chunk(ChannelState& state) {
  if (state.in_chunk) return;
  const std::uint16_t sid = state.channel.schema_id;
  if (sid != 0 && !schema_in_chunk_[sid - 1]) {
    append_schema_record(schemas_[sid - 1]);
    schema_in_chunk_[sid - 1] = true;
  }
  append_channel_record(state.channel);
  state.in_chunk = true;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  if (file_ == nullptr || failed_) require_open("write");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("hyq::mcap::Writer::write: unknown channel id " + std::to_string(channel_id));
  if (size != 0 && data == nullptr) throw std::invalid_argument("hyq::mcap::Writer::write: null data");
  ChannelState& state = channels_[channel_id - 1];
  ensure_in_chunk(state);

  // Message (op=0x05): channel_id, sequence, log_time, publish_time, data.
  const std::uint64_t offset_in_chunk = chunk_.size();
  ByteWriter w(chunk_);
  w.u8(kOpMessage);
  w.u64(2 + 4 + 8 + 8 + static_cast<std::uint64_t>(size));
  w.u16(channel_id);
  w.u32(sequence);
  w.u64(log_time_ns);
  w.u64(publish_time_ns);
  w.bytes(data, size);

  if (state.index.empty()) chunk_channels_.push_back(channel_id);
  state.index.emplace_back(log_time_ns, offset_in_chunk);
  ++state.message_count;

  if (chunk_messages_ == 0 || log_time_ns < chunk_start_time_) chunk_start_time_ = log_time_ns;
  if (chunk_messages_ == 0 || log_time_ns > chunk_end_time_) chunk_end_time_ = log_time_ns;
  ++chunk_messages_;

  if (stats_.message_count == 0 || log_time_ns < stats_.message_start_time) stats_.message_start_time = log_time_ns;
  if (stats_.message_count == 0 || log_time_ns > stats_.message_end_time) stats_.message_end_time = log_time_ns;
  ++stats_.message_count;

  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  if (chunk_messages_ == 0) {
    // Only Schema/Channel records (channels added, nothing written since):
    // they are valid data-section records on their own, no chunk needed.
    write_out(chunk_.data(), chunk_.size());
  } else {
    // Chunk (op=0x06): message_start_time, message_end_time,
    // uncompressed_size, uncompressed_crc, compression (""), records
    // (uint64 length-prefixed). The prefix goes through scratch_ and the
    // records are written straight from chunk_, without a copy.
    ChunkIndex index;
    index.message_start_time = chunk_start_time_;
    index.message_end_time = chunk_end_time_;
    index.chunk_start_offset = offset_;
    index.compression = "";
    index.compressed_size = chunk_.size();
    index.uncompressed_size = chunk_.size();

    scratch_.clear();
    ByteWriter w(scratch_);
    const std::uint64_t content_length = 8 + 8 + 8 + 4 + (4 + 0) + 8 + chunk_.size();
    w.u8(kOpChunk);
    w.u64(content_length);
    w.u64(chunk_start_time_);
    w.u64(chunk_end_time_);
    w.u64(chunk_.size());
    w.u32(crc32(chunk_.data(), chunk_.size()));
    w.str("");
    w.u64(chunk_.size());
    write_out(scratch_.data(), scratch_.size());
    write_out(chunk_.data(), chunk_.size());
    index.chunk_length = 1 + 8 + content_length;

    // Message Index (op=0x07) per channel in the chunk: channel_id,
    // Array<Tuple<log_time, offset in the uncompressed records>>.
    scratch_.clear();
    const std::uint64_t indexes_start = offset_;
    for (const std::uint16_t id : chunk_channels_) {
      ChannelState& state = channels_[id - 1];
      index.message_index_offsets[id] = indexes_start + scratch_.size();
      const std::size_t rec = w.begin_record(kOpMessageIndex);
      w.u16(id);
      w.u32(static_cast<std::uint32_t>(state.index.size() * 16));
      for (const auto& [log_time, offset] : state.index) {
        w.u64(log_time);
        w.u64(offset);
      }
      w.end_record(rec);
    }
    write_out(scratch_.data(), scratch_.size());
    index.message_index_length = scratch_.size();
    scratch_.clear();

    chunk_indexes_.push_back(std::move(index));
    ++stats_.chunk_count;
  }

  // Start the next chunk: keep every buffer's capacity.
  chunk_.clear();
  for (ChannelState& state : channels_) {
    state.index.clear();
    state.in_chunk = false;
  }
  schema_in_chunk_.assign(schema_in_chunk_.size(), false);
  chunk_channels_.clear();
  chunk_messages_ = 0;
  chunk_start_time_ = chunk_end_time_ = 0;
}

namespace {

// Summary records (op=0x03 Schema, 0x04 Channel, 0x08 Chunk Index), field by field as the spec lists them.
void write_schema_record(ByteWriter& w, const Schema& s) {
  const std::size_t rec = w.begin_record(kOpSchema);
  w.u16(s.id);
  w.str(s.name);
  w.str(s.encoding);
  w.str(s.data);
  w.end_record(rec);
}

void write_channel_record(ByteWriter& w, const Channel& c) {
  const std::size_t rec = w.begin_record(kOpChannel);
  w.u16(c.id);
  w.u16(c.schema_id);
  w.str(c.topic);
  w.str(c.message_encoding);
  const std::size_t map = w.begin_u32_length();
  for (const auto& [key, value] : c.metadata) {
    w.str(key);
    w.str(value);
  }
  w.end_u32_length(map);
  w.end_record(rec);
}

void write_chunk_index_record(ByteWriter& w, const ChunkIndex& c) {
  const std::size_t rec = w.begin_record(kOpChunkIndex);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.chunk_start_offset);
  w.u64(c.chunk_length);
  const std::size_t map = w.begin_u32_length();
  for (const auto& [channel, offset] : c.message_index_offsets) {
    w.u16(channel);
    w.u64(offset);
  }
  w.end_u32_length(map);
  w.u64(c.message_index_length);
  w.str(c.compression);
  w.u64(c.compressed_size);
  w.u64(c.uncompressed_size);
  w.end_record(rec);
}
}  // namespace

void Writer::write_summary_and_footer() {
  scratch_.clear();
  ByteWriter w(scratch_);

  // Data End (op=0x0F): CRC of every byte written so far, from the leading
  // magic to the last data record (as the reference readers compute it).
  w.u8(kOpDataEnd);
  w.u64(4);
  w.u32(data_crc_.value());
  write_out(scratch_.data(), scratch_.size());
  scratch_.clear();

  // Summary section, grouped by opcode. Remember each group for the
  // Summary Offset records.
  in_summary_ = true;
  const std::uint64_t summary_start = offset_;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start;
    std::uint64_t length;
  };
  std::vector<Group> groups;
  auto begin_group = [&](std::uint8_t opcode) { groups.push_back({opcode, summary_start + scratch_.size(), 0}); };
  auto end_group = [&]() { groups.back().length = summary_start + scratch_.size() - groups.back().start; };

  if (!schemas_.empty()) {
    begin_group(kOpSchema);
    for (const Schema& s : schemas_) {
      write_schema_record(w, s);
    }
    end_group();
  }
  if (!channels_.empty()) {
    begin_group(kOpChannel);
    for (const ChannelState& state : channels_) {
      write_channel_record(w, state.channel);
    }
    end_group();
  }

  // Statistics (op=0x0B), after the Channel records as the spec requires.
  begin_group(kOpStatistics);
  {
    const std::size_t rec = w.begin_record(kOpStatistics);
    w.u64(stats_.message_count);
    w.u16(static_cast<std::uint16_t>(schemas_.size()));
    w.u32(static_cast<std::uint32_t>(channels_.size()));
    w.u32(0);  // attachment_count
    w.u32(0);  // metadata_count
    w.u32(stats_.chunk_count);
    w.u64(stats_.message_start_time);
    w.u64(stats_.message_end_time);
    const std::size_t map = w.begin_u32_length();
    for (const ChannelState& state : channels_) {
      w.u16(state.channel.id);
      w.u64(state.message_count);
    }
    w.end_u32_length(map);
    w.end_record(rec);
  }
  end_group();

  // Chunk Index (op=0x08), one per chunk.
  if (!chunk_indexes_.empty()) {
    begin_group(kOpChunkIndex);
    for (const ChunkIndex& c : chunk_indexes_) {
      write_chunk_index_record(w, c);
    }
    end_group();
  }
  write_out(scratch_.data(), scratch_.size());
  scratch_.clear();

  // Summary Offset section (op=0x0E): group_opcode, group_start, group_length.
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    const std::size_t rec = w.begin_record(kOpSummaryOffset);
    w.u8(g.opcode);
    w.u64(g.start);
    w.u64(g.length);
    w.end_record(rec);
  }

  // Footer (op=0x02): summary_start, summary_offset_start, summary_crc. The
  // CRC covers the summary sections and the footer up to summary_crc.
  w.u8(kOpFooter);
  w.u64(8 + 8 + 4);
  w.u64(summary_start);
  w.u64(summary_offset_start);
  write_out(scratch_.data(), scratch_.size());
  scratch_.clear();
  in_summary_ = false;
  w.u32(summary_crc_.value());
  w.bytes(kMagic, sizeof kMagic);
  write_out(scratch_.data(), scratch_.size());
  scratch_.clear();
}

void Writer::close() {
  if (file_ == nullptr) return;
  if (failed_) {
    // An earlier error was already reported; keep PATH.part for inspection.
    std::fclose(file_);
    reset();
    return;
  }
  try {
    flush_chunk();
    write_summary_and_footer();
    if (std::fflush(file_) != 0) fail_io("flush");
    if (options_.sync_on_close && ::fsync(::fileno(file_)) != 0) fail_io("fsync");
  } catch (...) {
    std::fclose(file_);
    reset();
    throw;
  }
  const int closed = std::fclose(file_);
  file_ = nullptr;
  const std::string path = path_;
  const std::string part = part_path_;
  const std::string why = errno_text();
  reset();
  if (closed != 0) throw Error(part + ": close failed: " + why);
  // rename() is atomic: PATH is either the old file/absent or complete.
  if (std::rename(part.c_str(), path.c_str()) != 0)
    throw Error(part + ": cannot rename to " + path + ": " + errno_text());
  if (options_.sync_on_close) sync_parent_dir(path);
}

void Writer::write_out(const void* data, std::size_t size) {
  if (size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size) fail_io("write");
  offset_ += size;
  if (in_summary_)
    summary_crc_.update(data, size);
  else
    data_crc_.update(data, size);
}

void Writer::fail_io(const char* what) {
  failed_ = true;
  throw Error(part_path_ + ": " + what + " failed: " + errno_text());
}

}  // namespace hyq::mcap
