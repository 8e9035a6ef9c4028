#pragma once
// MCAP writer (https://mcap.dev/spec). File layout written:
//
//   Magic, Header,
//   data section: { Chunk (uncompressed, CRC'd), Message Index per channel }...,
//                 Data End (data_section_crc),
//   summary:      Schema..., Channel..., Statistics, Chunk Index...,
//   Summary Offset per group, Footer (summary_crc), Magic.
//
// Each chunk is self-contained: the Schema and Channel records of every
// channel with messages in it are repeated at the start of the chunk (the
// spec allows duplicates; a reader of a single chunk or of a damaged file then
// still decodes it). The file is written as PATH.part and renamed to PATH
// only by close(), so PATH is always a complete file.
//
// Thread-compatible: one thread at a time (the caller serialises).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hyq/mcap/crc32.hpp"
#include "hyq/mcap/types.hpp"

namespace hyq::mcap {

struct WriterOptions {
  // A chunk is closed once its records reach this many bytes.
  std::size_t chunk_size = 1024 * 1024;
  // fsync() the file before the rename in close(), so that after a power loss
  // PATH is either absent or complete.
  bool sync_on_close = true;
};

class Writer {
 public:
  Writer() = default;
  explicit Writer(WriterOptions options) : options_(options) {}
  ~Writer();  // finalises an open file like close(), swallowing errors
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Creates PATH.part (replacing a stale one) and writes Magic and Header.
  // Throws Error naming the file if it cannot be created.
  void open(const std::string& path, const std::string& profile = "", const std::string& library = "hyq_recorder");

  // Registers a schema and returns its id (1, 2, ...). Adding the same
  // name/encoding/data again returns the existing id.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);

  // Registers a channel and returns its id (1, 2, ...). schema_id is 0 (no
  // schema) or an id from add_schema(); anything else throws
  // std::invalid_argument.
  std::uint16_t add_channel(std::string_view topic, std::string_view message_encoding, std::uint16_t schema_id,
                            const std::map<std::string, std::string>& metadata = {});

  // Appends one Message record. Does not allocate in the steady state.
  // Throws std::invalid_argument for an unknown channel, Error on I/O errors.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::uint8_t* data, std::size_t size);

  // Flushes the last chunk, writes Data End, the summary and the Footer,
  // closes and renames PATH.part to PATH. No-op if not open.
  void close();

  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }  // the final path
  std::uint64_t message_count() const { return stats_.message_count; }
  std::uint32_t chunk_count() const { return stats_.chunk_count; }

 private:
  struct ChannelState {
    Channel channel;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> index;  // (log_time, offset) in chunk
    bool in_chunk = false;  // Channel record already written into the current chunk
    std::uint64_t message_count = 0;
  };

  void require_open(const char* what) const;
  void append_schema_record(const Schema& schema);
  void append_channel_record(const Channel& channel);
  void ensure_in_chunk(ChannelState& state);
  void flush_chunk();
  void write_summary_and_footer();
  void write_out(const void* data, std::size_t size);
  [[noreturn]] void fail_io(const char* what);
  void reset();

  WriterOptions options_;
  std::string path_;       // final path
  std::string part_path_;  // path + ".part", written until close()
  std::FILE* file_ = nullptr;
  bool failed_ = false;

  std::uint64_t offset_ = 0;  // bytes written to the file so far
  bool in_summary_ = false;   // write_out() feeds summary_crc_ instead of data_crc_
  Crc32 data_crc_;            // Data End data_section_crc: every byte before Data End
  Crc32 summary_crc_;         // Footer summary_crc

  std::vector<Schema> schemas_;  // id = index + 1
  std::vector<bool> schema_in_chunk_;
  std::vector<ChannelState> channels_;  // id = index + 1

  // Current chunk: the uncompressed records, reused from chunk to chunk.
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;
  std::uint64_t chunk_messages_ = 0;
  std::vector<std::uint16_t> chunk_channels_;  // channels with messages, first-seen order
  std::vector<std::uint8_t> scratch_;          // chunk prefix, message indexes, summary

  std::vector<ChunkIndex> chunk_indexes_;
  Statistics stats_;
};

}  // namespace hyq::mcap
