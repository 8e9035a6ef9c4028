// hyq::mcap::Writer -> hyq::mcap::Reader: records, chunks, log-time order,
// statistics, files without a summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <tuple>

#include "hyq/mcap/reader.hpp"
#include "hyq/mcap/writer.hpp"
#include "test_util.hpp"

namespace {

using hyq::mcap::MessageView;
using hyq::mcap::Reader;
using hyq::mcap::Writer;
using hyq::mcap::WriterOptions;

struct Message {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::vector<std::uint8_t> data;
  bool operator==(const Message& o) const {
    return std::tie(channel, sequence, log_time, publish_time, data) ==
           std::tie(o.channel, o.sequence, o.log_time, o.publish_time, o.data);
  }
  bool operator<(const Message& o) const {
    return std::tie(log_time, channel, sequence) < std::tie(o.log_time, o.channel, o.sequence);
  }
};

std::vector<Message> read_all(Reader& reader, const std::set<std::uint16_t>* channels = nullptr) {
  std::vector<Message> out;
  reader.read_messages(
      [&](const MessageView& m) {
        out.push_back({m.channel->id, m.sequence, m.log_time, m.publish_time,
                       std::vector<std::uint8_t>(m.data, m.data + m.size)});
      },
      channels);
  return out;
}

std::vector<std::uint8_t> payload(std::size_t i) {
  std::vector<std::uint8_t> p(8 + (i * 37) % 300);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>(i * 13 + k);
  return p;
}

const char* const kSchemaA = "module m { struct A { long x; }; };\n";
const char* const kSchemaB = "module m { struct B { double y[3]; }; };\n";

// Three channels with messages (the third one's log times lag behind, so
// chunks overlap in time), one channel without messages.
class RoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("trace.mcap");
    WriterOptions options;
    options.chunk_size = 8 * 1024;
    Writer writer(options);
    writer.open(path_, "x-hyq", "hyq_recorder test");
    const auto a = writer.add_schema("m::A", "omgidl", kSchemaA);
    const auto b = writer.add_schema("m::B", "omgidl", kSchemaB);
    EXPECT_EQ(writer.add_schema("m::A", "omgidl", kSchemaA), a) << "same schema, same id";
    c1_ = writer.add_channel("hyq/a", "cdr", a, {{"qos", "reliable"}, {"type", "m::A"}});
    c2_ = writer.add_channel("hyq/b", "cdr", a);
    c3_ = writer.add_channel("hyq/c", "cdr", b);
    unused_ = writer.add_channel("hyq/unused", "cdr", b);
    const std::uint16_t channels[] = {c1_, c2_, c1_, c3_, c2_, c1_};
    std::uint32_t seq[5] = {};
    for (std::size_t i = 0; i < 3000; ++i) {
      Message m;
      m.channel = channels[i % 6];
      m.sequence = seq[m.channel]++;
      m.log_time = 1'000'000'000ull + i * 1000;
      if (m.channel == c3_) m.log_time -= 20'000;  // arrives late
      m.publish_time = m.log_time - 300;
      m.data = payload(i);
      writer.write(m.channel, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
      sent_.push_back(std::move(m));
    }
    EXPECT_EQ(writer.message_count(), 3000u);
    writer.close();
    EXPECT_FALSE(writer.is_open());
  }

  hyq::test::TempDir dir_;
  std::string path_;
  std::uint16_t c1_ = 0, c2_ = 0, c3_ = 0, unused_ = 0;
  std::vector<Message> sent_;
};

TEST_F(RoundTrip, HeaderSchemasChannels) {
  Reader reader(path_);
  EXPECT_EQ(reader.header().profile, "x-hyq");
  EXPECT_EQ(reader.header().library, "hyq_recorder test");
  ASSERT_TRUE(reader.has_summary());

  ASSERT_EQ(reader.schemas().size(), 2u);
  const auto* a = reader.find_schema(1);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->name, "m::A");
  EXPECT_EQ(a->encoding, "omgidl");
  EXPECT_EQ(a->data, kSchemaA);
  EXPECT_EQ(reader.find_schema(2)->data, kSchemaB);

  ASSERT_EQ(reader.channels().size(), 4u);
  const auto* ca = reader.find_channel("hyq/a");
  ASSERT_NE(ca, nullptr);
  EXPECT_EQ(ca->id, c1_);
  EXPECT_EQ(ca->schema_id, 1);
  EXPECT_EQ(ca->message_encoding, "cdr");
  EXPECT_EQ(ca->metadata, (std::map<std::string, std::string>{{"qos", "reliable"}, {"type", "m::A"}}));
  EXPECT_EQ(reader.find_channel("hyq/c")->schema_id, 2);
  EXPECT_NE(reader.find_channel("hyq/unused"), nullptr);
  EXPECT_EQ(reader.find_channel("hyq/none"), nullptr);
}

TEST_F(RoundTrip, StatisticsAndChunkIndexes) {
  Reader reader(path_);
  ASSERT_TRUE(reader.statistics().has_value());
  const auto& s = *reader.statistics();
  EXPECT_EQ(s.message_count, 3000u);
  EXPECT_EQ(s.schema_count, 2u);
  EXPECT_EQ(s.channel_count, 4u);
  EXPECT_EQ(s.attachment_count, 0u);
  EXPECT_EQ(s.metadata_count, 0u);
  const auto [first, last] = std::minmax_element(
      sent_.begin(), sent_.end(), [](const Message& x, const Message& y) { return x.log_time < y.log_time; });
  EXPECT_EQ(s.message_start_time, first->log_time);
  EXPECT_EQ(s.message_end_time, last->log_time);
  std::map<std::uint16_t, std::uint64_t> counts = {{unused_, 0}};
  for (const Message& m : sent_) ++counts[m.channel];
  EXPECT_EQ(s.channel_message_counts, counts);

  // ~1 MB of payload in 8 KiB chunks.
  EXPECT_GT(s.chunk_count, 20u);
  ASSERT_EQ(reader.chunk_indexes().size(), s.chunk_count);
  std::uint64_t previous_end = 0;
  for (const auto& c : reader.chunk_indexes()) {
    EXPECT_EQ(c.compression, "");
    EXPECT_EQ(c.compressed_size, c.uncompressed_size);
    if (&c != &reader.chunk_indexes().back()) {
      EXPECT_GE(c.uncompressed_size, 8u * 1024);
    }
    EXPECT_LE(c.message_start_time, c.message_end_time);
    EXPECT_GT(c.chunk_start_offset, previous_end);
    EXPECT_FALSE(c.message_index_offsets.empty());
    EXPECT_GT(c.message_index_length, 0u);
    for (const auto& [channel, offset] : c.message_index_offsets) {
      EXPECT_GE(offset, c.chunk_start_offset + c.chunk_length);
      EXPECT_LT(offset, c.chunk_start_offset + c.chunk_length + c.message_index_length);
    }
    previous_end = c.chunk_start_offset + c.chunk_length;
  }
  EXPECT_TRUE(reader.verify_data_section_crc());
}

TEST_F(RoundTrip, MessagesInLogTimeOrder) {
  Reader reader(path_);
  const std::vector<Message> got = read_all(reader);
  ASSERT_EQ(got.size(), sent_.size());
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end(),
                             [](const Message& x, const Message& y) { return x.log_time < y.log_time; }));
  std::vector<Message> expected = sent_;
  std::sort(expected.begin(), expected.end());
  std::vector<Message> sorted_got = got;
  std::sort(sorted_got.begin(), sorted_got.end());
  EXPECT_TRUE(sorted_got == expected);
  // The late channel's messages really did overlap other chunks.
  EXPECT_NE(got.front().channel, sent_.front().channel);
}

TEST_F(RoundTrip, ChannelFilter) {
  Reader reader(path_);
  const std::set<std::uint16_t> only = {c3_};
  const std::vector<Message> got = read_all(reader, &only);
  std::vector<Message> expected;
  for (const Message& m : sent_)
    if (m.channel == c3_) expected.push_back(m);
  EXPECT_EQ(got, expected);  // c3's own messages are in order already
}

TEST_F(RoundTrip, LinearScanWithoutSummary) {
  // Keep Magic, Header and the data section (through Data End), then a
  // Footer without summary: a valid MCAP file that only a linear scan reads.
  std::vector<std::uint8_t> bytes = hyq::test::read_bytes(path_);
  const std::size_t footer = bytes.size() - 8 - 29;
  const std::uint64_t summary_start = hyq::test::get_u64(bytes, footer + 9);
  ASSERT_EQ(bytes[summary_start - 13], 0x0F) << "Data End right before the summary";
  bytes.resize(summary_start);
  const std::uint8_t footer_record[29] = {0x02, 20};  // opcode, length 20, zeros
  bytes.insert(bytes.end(), footer_record, footer_record + 29);
  bytes.insert(bytes.end(), hyq::mcap::kMagic, hyq::mcap::kMagic + 8);
  const std::string unindexed = dir_.file("unindexed.mcap");
  hyq::test::write_bytes(unindexed, bytes);

  Reader full(path_);
  Reader reader(unindexed);
  EXPECT_FALSE(reader.has_summary());
  EXPECT_FALSE(reader.statistics().has_value());
  EXPECT_EQ(reader.schemas().size(), 2u);
  EXPECT_EQ(reader.channels().size(), 4u) << "also the channel without messages";
  EXPECT_EQ(reader.chunk_indexes().size(), full.chunk_indexes().size());
  EXPECT_EQ(read_all(reader), read_all(full));
  EXPECT_TRUE(reader.verify_data_section_crc());
}

TEST(McapWriter, EqualLogTimesKeepWriteOrder) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("ties.mcap");
  WriterOptions options;
  options.chunk_size = 256;  // many chunks, all with the same time
  Writer writer(options);
  writer.open(path);
  const auto s = writer.add_schema("m::A", "omgidl", kSchemaA);
  const auto c = writer.add_channel("t", "cdr", s);
  for (std::uint32_t i = 0; i < 100; ++i) {
    const auto p = payload(i);
    writer.write(c, i, 42, 42, p.data(), p.size());
  }
  writer.close();
  Reader reader(path);
  const auto got = read_all(reader);
  ASSERT_EQ(got.size(), 100u);
  for (std::uint32_t i = 0; i < 100; ++i) EXPECT_EQ(got[i].sequence, i);
}

TEST(McapWriter, EmptyFile) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("empty.mcap");
  Writer writer;
  writer.open(path);
  writer.close();
  Reader reader(path);
  EXPECT_EQ(reader.header().library, "hyq_recorder");
  EXPECT_EQ(reader.header().profile, "");
  ASSERT_TRUE(reader.statistics());
  EXPECT_EQ(reader.statistics()->message_count, 0u);
  EXPECT_EQ(reader.statistics()->message_start_time, 0u);
  EXPECT_EQ(reader.statistics()->chunk_count, 0u);
  EXPECT_TRUE(reader.chunk_indexes().empty());
  EXPECT_TRUE(read_all(reader).empty());
  EXPECT_TRUE(reader.verify_data_section_crc());
}

TEST(McapWriter, ChannelsWithoutMessages) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("idle.mcap");
  {
    Writer writer;
    writer.open(path);
    const auto s = writer.add_schema("m::A", "omgidl", kSchemaA);
    writer.add_channel("a", "cdr", s);
    writer.add_channel("raw", "x-bytes", 0);  // no schema
  }                                           // the destructor finalises the file
  Reader reader(path);
  EXPECT_EQ(reader.channels().size(), 2u);
  EXPECT_EQ(reader.find_channel("raw")->schema_id, 0);
  EXPECT_EQ(reader.statistics()->channel_count, 2u);
  EXPECT_EQ(reader.statistics()->chunk_count, 0u);
  EXPECT_TRUE(read_all(reader).empty());
  EXPECT_TRUE(reader.verify_data_section_crc());
}

TEST(McapWriter, MessageLargerThanAChunkAndEmptyMessage) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("large.mcap");
  WriterOptions options;
  options.chunk_size = 1024;
  Writer writer(options);
  writer.open(path);
  const auto c = writer.add_channel("big", "x-bytes", 0);
  std::vector<std::uint8_t> big(100'000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i % 251);
  writer.write(c, 0, 10, 10, big.data(), big.size());
  writer.write(c, 1, 20, 20, nullptr, 0);
  writer.write(c, 2, 30, 30, big.data(), big.size());
  writer.close();
  Reader reader(path);
  const auto got = read_all(reader);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].data, big);
  EXPECT_TRUE(got[1].data.empty());
  EXPECT_EQ(got[2].data, big);
  EXPECT_EQ(reader.chunk_indexes().size(), 2u);  // the empty message shares the last chunk
}

TEST(McapWriter, ReusableForAnotherFile) {
  hyq::test::TempDir dir;
  Writer writer;
  for (const char* name : {"one.mcap", "two.mcap"}) {
    writer.open(dir.file(name));
    const auto c = writer.add_channel(name, "x-bytes", 0);
    const auto p = payload(1);
    writer.write(c, 0, 5, 5, p.data(), p.size());
    writer.close();
    Reader reader(dir.file(name));
    EXPECT_EQ(reader.statistics()->message_count, 1u);
    EXPECT_EQ(reader.channels().size(), 1u);
    EXPECT_EQ(reader.channels().begin()->second.topic, name);
  }
}

// A file written by hand: messages outside chunks, no summary (the reader's
// linear scan and loose-message path, independent of hyq::mcap::Writer).
void put_record(std::vector<std::uint8_t>& out, std::uint8_t op, const std::vector<std::uint8_t>& content) {
  out.push_back(op);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(content.size() >> (8 * i)));
  out.insert(out.end(), content.begin(), content.end());
}
void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_str(std::vector<std::uint8_t>& out, const std::string& s) {
  put_le(out, s.size(), 4);
  out.insert(out.end(), s.begin(), s.end());
}

TEST(McapReader, UnchunkedFileWithoutSummary) {
  std::vector<std::uint8_t> f(hyq::mcap::kMagic, hyq::mcap::kMagic + 8);
  std::vector<std::uint8_t> c;
  put_str(c, "ros1");
  put_str(c, "by hand");
  put_record(f, 0x01, c);  // Header
  c.clear();
  put_le(c, 7, 2);
  put_str(c, "m::A");
  put_str(c, "omgidl");
  put_str(c, kSchemaA);
  put_record(f, 0x03, c);  // Schema 7
  c.clear();
  put_le(c, 3, 2);
  put_le(c, 7, 2);
  put_str(c, "loose");
  put_str(c, "cdr");
  put_le(c, 0, 4);
  put_record(f, 0x04, c);  // Channel 3
  for (const std::uint64_t t : {300, 100, 200}) {
    c.clear();
    put_le(c, 3, 2);
    put_le(c, t / 100, 4);
    put_le(c, t, 8);
    put_le(c, t + 1, 8);
    c.push_back(static_cast<std::uint8_t>(t / 100));
    put_record(f, 0x05, c);  // Message
  }
  c.clear();
  put_le(c, 0, 4);
  put_record(f, 0x0F, c);  // Data End, no CRC
  c.assign(20, 0);
  put_record(f, 0x02, c);  // Footer, no summary
  f.insert(f.end(), hyq::mcap::kMagic, hyq::mcap::kMagic + 8);

  hyq::test::TempDir dir;
  const std::string path = dir.file("hand.mcap");
  hyq::test::write_bytes(path, f);
  Reader reader(path);
  EXPECT_EQ(reader.header().profile, "ros1");
  EXPECT_EQ(reader.find_schema(7)->name, "m::A");
  EXPECT_EQ(reader.find_channel("loose")->id, 3);
  const auto got = read_all(reader);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].log_time, 100u);
  EXPECT_EQ(got[0].publish_time, 101u);
  EXPECT_EQ(got[0].sequence, 1u);
  EXPECT_EQ(got[0].data, std::vector<std::uint8_t>{1});
  EXPECT_EQ(got[1].log_time, 200u);
  EXPECT_EQ(got[2].log_time, 300u);
  EXPECT_FALSE(reader.verify_data_section_crc()) << "no CRC in this file";
}

}  // namespace
