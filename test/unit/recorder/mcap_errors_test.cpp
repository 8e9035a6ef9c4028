// Failure behaviour: PATH.part until close(), killed writers, truncated and
// corrupted files, misuse of the Writer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <tuple>
#include <vector>

#include "hyq/mcap/reader.hpp"
#include "hyq/mcap/recover.hpp"
#include "hyq/mcap/writer.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using hyq::mcap::Error;
using hyq::mcap::Reader;
using hyq::mcap::Writer;
using hyq::mcap::WriterOptions;
using ::testing::HasSubstr;

// A small valid trace: 2 channels, 600 messages in several chunks.
// before_close runs while the file is still open.
template <class F>
void write_trace(const std::string& path, std::size_t messages, F&& before_close) {
  WriterOptions options;
  options.chunk_size = 4096;
  Writer writer(options);
  writer.open(path);
  const auto s = writer.add_schema("m::A", "omgidl", "module m { struct A { long x; }; };");
  const auto a = writer.add_channel("a", "cdr", s);
  const auto b = writer.add_channel("b", "cdr", s);
  std::vector<std::uint8_t> data(40);
  for (std::size_t i = 0; i < messages; ++i) {
    for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<std::uint8_t>(i + k);
    writer.write(i % 2 ? a : b, static_cast<std::uint32_t>(i), 1000 + i, 1000 + i, data.data(), data.size());
  }
  before_close();
  writer.close();
}

void write_trace(const std::string& path, std::size_t messages = 600) {
  write_trace(path, messages, [] {});
}

// Runs f and returns the Error's message ("" if nothing was thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::size_t count_messages(const std::string& path) {
  Reader reader(path);
  std::size_t n = 0;
  reader.read_messages([&](const hyq::mcap::MessageView&) { ++n; });
  return n;
}

TEST(McapPartFile, WrittenAsPartThenRenamed) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("run.mcap");
  Writer writer;
  writer.open(path);
  EXPECT_EQ(writer.path(), path);
  const auto c = writer.add_channel("a", "x-bytes", 0);
  const std::uint8_t byte = 1;
  writer.write(c, 0, 1, 1, &byte, 1);
  EXPECT_TRUE(fs::exists(path + ".part"));
  EXPECT_FALSE(fs::exists(path)) << "PATH must not exist before close()";
  writer.close();
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));
  EXPECT_EQ(count_messages(path), 1u);
  writer.close();  // a second close() is a no-op
}

TEST(McapPartFile, ReplacesStalePartAndOldFile) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("run.mcap");
  hyq::test::write_bytes(path + ".part", std::vector<std::uint8_t>(100, 0xAB));
  hyq::test::write_bytes(path, std::vector<std::uint8_t>(10, 0xCD));
  write_trace(path);
  EXPECT_FALSE(fs::exists(path + ".part"));
  EXPECT_EQ(count_messages(path), 600u);
}

TEST(McapPartFile, KilledWriterLeavesOnlyPart) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("killed.mcap");
  // The child writes several chunks, then dies without close().
  EXPECT_EXIT(write_trace(path, 5000, [] { std::raise(SIGKILL); }), ::testing::KilledBySignal(SIGKILL), "");
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(path + ".part"));
  EXPECT_GT(fs::file_size(path + ".part"), 4096u) << "completed chunks are on disk";
  const std::string what = error_of([&] { Reader reader(path + ".part"); });
  EXPECT_THAT(what, HasSubstr(path + ".part"));
  EXPECT_THAT(what, HasSubstr("truncated"));
}

TEST(McapPartFile, DestructorFinalises) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("scoped.mcap");
  {
    WriterOptions options;
    options.chunk_size = 4096;
    Writer writer(options);
    writer.open(path);
    const auto c = writer.add_channel("a", "x-bytes", 0);
    const std::uint8_t byte = 7;
    for (std::uint32_t i = 0; i < 10; ++i) writer.write(c, i, i, i, &byte, 1);
  }
  EXPECT_EQ(count_messages(path), 10u);
}

TEST(McapWriterErrors, CannotCreateNamesTheFile) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("no/such/dir/run.mcap");
  Writer writer;
  const std::string what = error_of([&] { writer.open(path); });
  EXPECT_THAT(what, HasSubstr(path + ".part"));
  EXPECT_THAT(what, HasSubstr("No such file or directory"));
  EXPECT_FALSE(writer.is_open());
}

TEST(McapWriterErrors, Misuse) {
  hyq::test::TempDir dir;
  Writer writer;
  const std::uint8_t byte = 0;
  EXPECT_THROW(writer.write(1, 0, 0, 0, &byte, 1), std::logic_error);
  EXPECT_THROW(writer.add_channel("a", "cdr", 0), std::logic_error);
  writer.open(dir.file("misuse.mcap"));
  EXPECT_THROW(writer.open(dir.file("other.mcap")), std::logic_error);
  EXPECT_THROW(writer.add_channel("a", "cdr", 1), std::invalid_argument) << "schema 1 does not exist";
  const auto c = writer.add_channel("a", "cdr", 0);
  EXPECT_THROW(writer.write(c + 1, 0, 0, 0, &byte, 1), std::invalid_argument);
  EXPECT_THROW(writer.write(0, 0, 0, 0, &byte, 1), std::invalid_argument);
  EXPECT_THROW(writer.write(c, 0, 0, 0, nullptr, 5), std::invalid_argument);
  writer.write(c, 0, 0, 0, &byte, 1);
  writer.close();
  EXPECT_EQ(count_messages(dir.file("misuse.mcap")), 1u);
}

TEST(McapWriterErrors, WriteFailureIsReported) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // /dev/full: every write fails with ENOSPC. The Writer writes PATH.part,
  // so point a symlink named like that at /dev/full.
  hyq::test::TempDir dir;
  const std::string path = dir.file("full.mcap");
  fs::create_symlink("/dev/full", path + ".part");
  Writer writer;
  std::string what = error_of([&] {
    writer.open(path);
    const auto c = writer.add_channel("a", "x-bytes", 0);
    std::vector<std::uint8_t> data(100'000);
    for (int i = 0; i < 100; ++i) writer.write(c, 0, 0, 0, data.data(), data.size());
    writer.close();
  });
  EXPECT_THAT(what, HasSubstr(path + ".part"));
  EXPECT_THAT(what, HasSubstr("No space left on device"));
  writer.close();  // releases the file, leaves PATH absent
  EXPECT_FALSE(writer.is_open());
  EXPECT_FALSE(fs::exists(path));
}

class McapCorruptFile : public ::testing::Test {
 protected:
  void SetUp() override {
    good_ = dir_.file("good.mcap");
    write_trace(good_);
    bytes_ = hyq::test::read_bytes(good_);
  }
  std::string write_variant(const std::string& name, const std::vector<std::uint8_t>& bytes) {
    const std::string path = dir_.file(name);
    hyq::test::write_bytes(path, bytes);
    return path;
  }
  std::uint64_t summary_start() const { return hyq::test::get_u64(bytes_, bytes_.size() - 8 - 29 + 9); }

  hyq::test::TempDir dir_;
  std::string good_;
  std::vector<std::uint8_t> bytes_;
};

TEST_F(McapCorruptFile, MissingFile) {
  const std::string path = dir_.file("absent.mcap");
  const std::string what = error_of([&] { Reader reader(path); });
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr("cannot open"));
}

TEST_F(McapCorruptFile, Truncated) {
  for (const std::size_t size : {std::size_t{0}, std::size_t{5}, std::size_t{8}, std::size_t{40}, bytes_.size() / 2,
                                 bytes_.size() - 9, bytes_.size() - 1}) {
    const std::vector<std::uint8_t> cut(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(size));
    const std::string path = write_variant("cut" + std::to_string(size) + ".mcap", cut);
    const std::string what = error_of([&] { Reader reader(path); });
    EXPECT_THAT(what, HasSubstr(path)) << "size " << size;
    if (size >= 8)
      EXPECT_THAT(what, HasSubstr("truncated")) << "size " << size;
    else
      EXPECT_THAT(what, HasSubstr("not an MCAP file")) << "size " << size;
  }
}

TEST_F(McapCorruptFile, NotMcap) {
  std::vector<std::uint8_t> bytes = bytes_;
  bytes[1] = 'X';
  const std::string path = write_variant("magic.mcap", bytes);
  EXPECT_THAT(error_of([&] { Reader reader(path); }), HasSubstr(path + ": not an MCAP file: bad leading magic"));
}

TEST_F(McapCorruptFile, ChunkCrcMismatch) {
  Reader good(good_);
  const auto& chunk = good.chunk_indexes().at(1);
  std::vector<std::uint8_t> bytes = bytes_;
  bytes.at(chunk.chunk_start_offset + chunk.chunk_length - 5) ^= 0x01;  // inside a message's data
  const std::string path = write_variant("chunk.mcap", bytes);
  Reader reader(path);  // the summary is intact
  const std::string what = error_of([&] { reader.read_messages([](const hyq::mcap::MessageView&) {}); });
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr("chunk at offset " + std::to_string(chunk.chunk_start_offset)));
  EXPECT_THAT(what, HasSubstr("CRC mismatch"));
  EXPECT_THAT(error_of([&] { reader.verify_data_section_crc(); }), HasSubstr("data section CRC mismatch"));
}

TEST_F(McapCorruptFile, SummaryCrcMismatch) {
  std::vector<std::uint8_t> bytes = bytes_;
  bytes.at(summary_start() + 20) ^= 0x40;
  const std::string path = write_variant("summary.mcap", bytes);
  const std::string what = error_of([&] { Reader reader(path); });
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr("summary CRC mismatch"));
}

TEST_F(McapCorruptFile, ChunkIndexPointingElsewhere) {
  // Move the first Chunk Index's chunk_start_offset and drop the summary
  // CRC (0 = not available), so that only the index itself is wrong.
  Reader good(good_);
  const std::uint64_t wrong = good.chunk_indexes().at(0).chunk_start_offset + 1;
  std::vector<std::uint8_t> bytes = bytes_;
  bool patched = false;
  for (std::size_t at = summary_start(); at + 8 <= bytes.size(); ++at) {
    if (bytes[at] == 0x08 && hyq::test::get_u64(bytes, at + 9 + 16) == wrong - 1) {  // Chunk Index record
      hyq::test::put_u64(bytes, at + 9 + 16, wrong);
      patched = true;
      break;
    }
  }
  ASSERT_TRUE(patched);
  hyq::test::put_u32(bytes, bytes.size() - 8 - 4, 0);
  const std::string path = write_variant("index.mcap", bytes);
  Reader reader(path);
  const std::string what = error_of([&] { reader.read_messages([](const hyq::mcap::MessageView&) {}); });
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr("expected a Chunk record"));
}

TEST_F(McapCorruptFile, FooterPointingOutside) {
  std::vector<std::uint8_t> bytes = bytes_;
  hyq::test::put_u64(bytes, bytes.size() - 8 - 29 + 9, bytes.size() + 100);  // summary_start
  const std::string path = write_variant("footer.mcap", bytes);
  const std::string what = error_of([&] { Reader reader(path); });
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr("summary_start"));
}

}  // namespace

// --- recovery of unfinished files (hyq/mcap/recover.hpp)

namespace {

// Every message of a file as (sequence, log time, first data byte, channel topic).
std::vector<std::tuple<std::uint32_t, std::uint64_t, std::uint8_t, std::string>> messages_of(const std::string& path) {
  Reader reader(path);
  std::vector<std::tuple<std::uint32_t, std::uint64_t, std::uint8_t, std::string>> out;
  reader.read_messages(
      [&](const hyq::mcap::MessageView& m) { out.emplace_back(m.sequence, m.log_time, m.data[0], m.channel->topic); });
  return out;
}

}  // namespace

TEST(McapRecover, AKilledWritersPartKeepsEveryCompleteChunk) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("killed.mcap");
  EXPECT_EXIT(write_trace(path, 5000, [] { std::raise(SIGKILL); }), ::testing::KilledBySignal(SIGKILL), "");
  ASSERT_TRUE(fs::exists(path + ".part"));
  const std::string out = dir.file("recovered.mcap");
  const hyq::mcap::RecoveryReport r = hyq::mcap::recover(path + ".part", out);
  EXPECT_FALSE(r.complete);
  EXPECT_THAT(r.stopped_at, HasSubstr("offset"));
  EXPECT_EQ(r.file_size, fs::file_size(path + ".part"));
  EXPECT_LE(r.bytes_used, r.file_size);
  EXPECT_GT(r.bytes_used, r.file_size - 4096 - 1024) << "at most the last, unfinished chunk is lost";
  EXPECT_GE(r.chunks, 40u);
  EXPECT_EQ(r.channels, 2u);
  EXPECT_EQ(r.messages_without_channel, 0u);
  // the messages are the first ones written, unchanged, in order
  const auto got = messages_of(out);
  ASSERT_EQ(got.size(), r.messages);
  ASSERT_GT(got.size(), 4500u);
  ASSERT_LT(got.size(), 5000u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(std::get<0>(got[i]), i);
    ASSERT_EQ(std::get<1>(got[i]), 1000 + i);
    ASSERT_EQ(std::get<2>(got[i]), static_cast<std::uint8_t>(i));
    ASSERT_EQ(std::get<3>(got[i]), i % 2 ? "a" : "b");
  }
  EXPECT_EQ(r.first_log_time, 1000u);
  EXPECT_EQ(r.last_log_time, 1000 + got.size() - 1);
}

TEST(McapRecover, ACompleteFileIsCopiedWhole) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("whole.mcap");
  write_trace(path);
  const hyq::mcap::RecoveryReport r = hyq::mcap::recover(path, dir.file("copy.mcap"));
  EXPECT_TRUE(r.complete);
  EXPECT_TRUE(r.stopped_at.empty());
  EXPECT_EQ(r.messages, 600u);
  EXPECT_EQ(messages_of(dir.file("copy.mcap")), messages_of(path));
}

TEST(McapRecover, ADamagedChunkEndsTheRecoveryThere) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("damaged.mcap");
  write_trace(path);
  std::uint64_t middle_chunk_byte = 0;
  {
    Reader reader(path);
    const auto& chunk = reader.chunk_indexes()[reader.chunk_indexes().size() / 2];
    middle_chunk_byte = chunk.chunk_start_offset + chunk.chunk_length - 20;  // in its last message's data
  }
  std::vector<std::uint8_t> bytes = hyq::test::read_bytes(path);
  // one byte of a message in the middle chunk flipped: that chunk's CRC fails
  bytes[middle_chunk_byte] ^= 0xFF;
  hyq::test::write_bytes(path, bytes);
  const hyq::mcap::RecoveryReport r = hyq::mcap::recover(path, dir.file("out.mcap"));
  EXPECT_FALSE(r.complete);
  EXPECT_THAT(r.stopped_at, HasSubstr("damaged Chunk record"));
  EXPECT_THAT(r.stopped_at, HasSubstr("CRC mismatch"));
  EXPECT_GT(r.messages, 100u);
  EXPECT_LT(r.messages, 600u);
  EXPECT_EQ(messages_of(dir.file("out.mcap")).size(), r.messages);
}

TEST(McapRecover, NotAnMcapFileIsAnErrorNamingIt) {
  hyq::test::TempDir dir;
  const std::string path = dir.file("text.mcap.part");
  hyq::test::write_bytes(path, {'h', 'e', 'l', 'l', 'o'});
  EXPECT_THAT(error_of([&] { hyq::mcap::recover(path, dir.file("out.mcap")); }),
              HasSubstr(path + ": not an MCAP file"));
  EXPECT_FALSE(fs::exists(dir.file("out.mcap")));
}
