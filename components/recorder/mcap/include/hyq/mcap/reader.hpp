#pragma once
// MCAP reader (https://mcap.dev/spec) for uncompressed files such as the
// Writer's. On open it checks both magics, the Header and the Footer, and
// reads the summary section (verifying summary_crc): Schemas, Channels,
// Statistics, Chunk Indexes. Messages are then read chunk by chunk through the
// Chunk Indexes, in log-time order, verifying each chunk's CRC. A file
// without a summary (or without Chunk Indexes) is scanned linearly instead.
//
// Every error is an hyq::mcap::Error whose message starts with the path.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "hyq/mcap/types.hpp"

namespace hyq::mcap {

// One message as handed to the read_messages() callback. data points into the
// reader's chunk buffer and is valid during the callback only.
struct MessageView {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;  // nullptr for schema id 0
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

class Reader {
 public:
  // Opens and validates the file; throws Error naming it if it is not a
  // complete MCAP file (bad magic, truncated, corrupt summary, ...).
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::string& path() const { return path_; }
  std::uint64_t file_size() const { return size_; }
  const Header& header() const { return header_; }
  const Footer& footer() const { return footer_; }
  bool has_summary() const { return footer_.summary_start != 0; }

  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  // The Statistics record, if the file has one.
  const std::optional<Statistics>& statistics() const { return statistics_; }
  // From the summary, or (linear scan) one per Chunk found in the data section.
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }

  const Channel* find_channel(std::string_view topic) const;
  const Schema* find_schema(std::uint16_t id) const;

  // Calls on_message for every message, in log-time order (equal times: in
  // file order). With channel_ids, only messages on those channels. Verifies
  // the CRC of every chunk it reads.
  void read_messages(const std::function<void(const MessageView&)>& on_message,
                     const std::set<std::uint16_t>* channel_ids = nullptr);

  // Reads the whole data section and checks Data End's data_section_crc.
  // Returns false if the file carries no such CRC (0); throws on a mismatch.
  bool verify_data_section_crc();

 private:
  struct Source;

  [[noreturn]] void fail(const std::string& what) const;
  void read_at(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) const;
  void read_summary(std::uint64_t footer_offset);
  void scan_data_section(std::uint64_t footer_offset);
  void add_schema(Schema schema);
  void add_channel(Channel channel);
  void load_chunk(const ChunkIndex& index, const std::set<std::uint16_t>* channel_ids, Source& out);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
  std::uint64_t header_end_ = 0;  // file offset just past the Header record
  Header header_;
  Footer footer_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::optional<Statistics> statistics_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<std::uint64_t> loose_messages_;  // offsets of Message records outside chunks
};

}  // namespace hyq::mcap
