#pragma once
// Allocation counting for the tests that a hot call does not allocate: link
// hyq_test_alloc_counter (test/support/CMakeLists.txt) and compare counts
// around the call.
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
