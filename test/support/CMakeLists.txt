# Shared pieces of the tests.
# The counting allocator of the no-allocation tests (an object library: the
# replacement operator new and malloc are linked in whether or not referenced).
add_library(hyq_test_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(hyq_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
