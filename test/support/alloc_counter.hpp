#pragma once
// Allocation counting for the tests that a hot call does not allocate: link
// hyq_test_alloc_counter (test/support/CMakeLists.txt) and compare counts
// around the call.
namespace hyq::test {

long newCalls();     ///< global operator new calls so far (all forms)
long mallocCalls();  ///< malloc, calloc, realloc, aligned_alloc, posix_memalign calls so far

/// Counts from its construction on.
struct AllocationCount {
  long news0 = newCalls(), mallocs0 = mallocCalls();
  long news() const { return newCalls() - news0; }
  long mallocs() const { return mallocCalls() - mallocs0; }
};

}  // namespace hyq::test
