#pragma once
// Allocation counting for the tests that a hot call does not allocate: link
// hyq_test_alloc_counter (test/support/CMakeLists.txt) and compare counts
// around the call.
// A sanitizer build owns the allocator: there the counts stay 0 and the
// no-allocation tests skip themselves (they run in the release build).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HYQ_ALLOCATION_COUNTING 0
#else
#define HYQ_ALLOCATION_COUNTING 1
#endif
#define HYQ_SKIP_WITHOUT_ALLOCATION_COUNTING() \
  if (!HYQ_ALLOCATION_COUNTING) GTEST_SKIP() << "a sanitizer owns the allocator: counted in the release build"

namespace hyq::test {

long new_calls();     ///< global operator new calls so far (all forms)
long malloc_calls();  ///< malloc, calloc, realloc, aligned_alloc, posix_memalign calls so far

/// Counts from its construction on.
struct AllocationCount {
  long news0 = new_calls(), mallocs0 = malloc_calls();
  long news() const { return new_calls() - news0; }
  long mallocs() const { return malloc_calls() - mallocs0; }
};

}  // namespace hyq::test
