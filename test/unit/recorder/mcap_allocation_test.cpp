// Writer::write() must not allocate per message once its buffers have grown
// (the recorder calls it 4-10 k times per second). Counts calls of the global
// operator new, which this test binary replaces.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hyq/mcap/writer.hpp"
#include "test_util.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::size_t> g_allocations{0};
}  // namespace

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)  // a sanitizer owns the allocator
void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {

// Allocations made while running f.
template <class F>
std::size_t allocations_in(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations;
}

TEST(McapWriterAllocation, NoAllocationPerMessageInSteadyState) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "a sanitizer owns the allocator: counted in the release build";
#endif
  hyq::test::TempDir dir;
  hyq::mcap::WriterOptions options;
  options.chunk_size = 64 * 1024;
  options.sync_on_close = false;
  hyq::mcap::Writer writer(options);
  writer.open(dir.file("alloc.mcap"));
  const auto s = writer.add_schema("m::A", "omgidl", "module m { struct A { double q[12]; }; };");
  const std::uint16_t channels[] = {writer.add_channel("a", "cdr", s), writer.add_channel("b", "cdr", s),
                                    writer.add_channel("c", "cdr", s)};
  std::vector<std::uint8_t> data(300, 0x5A);
  std::uint64_t t = 0;
  auto write_messages = [&](std::size_t n) {
    for (std::size_t i = 0; i < n; ++i, ++t)
      writer.write(channels[i % 3], static_cast<std::uint32_t>(t), t * 1000, t * 1000, data.data(), data.size());
  };

  write_messages(2000);  // warm-up: several chunks, buffers reach their size
  ASSERT_GT(writer.chunk_count(), 3u);

  // Within a chunk: no allocation at all. Start right after a chunk was
  // written; 100 messages (~33 KB) then fit in the next one.
  const std::uint32_t chunks_before = writer.chunk_count();
  while (writer.chunk_count() == chunks_before) write_messages(1);
  const std::size_t within = allocations_in([&] { write_messages(100); });
  EXPECT_EQ(within, 0u);
  EXPECT_EQ(writer.chunk_count(), chunks_before + 1);

  // Across many chunks: a few allocations per chunk (its Chunk Index entry),
  // none per message.
  const std::uint32_t before = writer.chunk_count();
  const std::size_t n = allocations_in([&] { write_messages(20'000); });
  const std::uint32_t chunks = writer.chunk_count() - before;
  ASSERT_GT(chunks, 50u);
  EXPECT_LE(n, 8u * chunks) << n << " allocations for 20000 messages in " << chunks << " chunks";
  writer.close();
}

}  // namespace
