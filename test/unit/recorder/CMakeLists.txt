# Unit tests of the recorder's MCAP writer/reader (hyq_mcap), the IDL parser
# and CDR decoder (hyq_idl_cdr) and the hyq_trace tool.
include(GoogleTest)

add_executable(hyq_mcap_tests
  crc32_test.cpp
  mcap_roundtrip_test.cpp
  mcap_errors_test.cpp
  mcap_allocation_test.cpp)
target_link_libraries(hyq_mcap_tests PRIVATE hyq_mcap GTest::gmock GTest::gtest_main)
gtest_discover_tests(hyq_mcap_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS recorder)

add_executable(hyq_idl_cdr_tests
  idl_parser_test.cpp
  cdr_decoder_test.cpp
  csv_layout_test.cpp)
target_link_libraries(hyq_idl_cdr_tests PRIVATE hyq_idl_cdr hyq_msgs GTest::gmock GTest::gtest_main)
gtest_discover_tests(hyq_idl_cdr_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS recorder)

# End-to-end: hyq_trace on a written trace, and the independent @mcap/core
# check (test/tools/mcap_check.mjs; skipped while test/tools/node_modules is
# absent, see test/tools/package.json).
find_program(HYQ_NODE_EXECUTABLE node)
add_executable(hyq_trace_tests
  trace_cli_test.cpp
  mcap_check_test.cpp)
target_link_libraries(hyq_trace_tests PRIVATE hyq_mcap hyq_msgs GTest::gmock GTest::gtest_main)
target_compile_definitions(hyq_trace_tests PRIVATE
  HYQ_TRACE_EXE="$<TARGET_FILE:hyq_trace>"
  HYQ_TOOLS_DIR="${HYQ_SOURCE_DIR}/test/tools"
  HYQ_NODE_EXE="$<IF:$<BOOL:${HYQ_NODE_EXECUTABLE}>,${HYQ_NODE_EXECUTABLE},node>")
add_dependencies(hyq_trace_tests hyq_trace)
gtest_discover_tests(hyq_trace_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS recorder)
