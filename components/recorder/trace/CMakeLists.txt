# hyq_idl_cdr: OMG IDL parser (the schemas the recorder stores, encoding
# "omgidl") and a CDR (XCDR1) decoder into dynamic values and CSV rows.
add_library(hyq_idl_cdr STATIC
  src/idl_parser.cpp
  src/cdr_decoder.cpp
  src/csv_layout.cpp)
target_include_directories(hyq_idl_cdr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(hyq_idl_cdr PUBLIC cxx_std_17)

# hyq_trace: lists and exports recorded MCAP traces (docs/recording.md).
add_executable(hyq_trace
  src/main.cpp
  src/trace_info.cpp
  src/trace_csv.cpp
  src/trace_recover.cpp)
target_link_libraries(hyq_trace PRIVATE hyq_mcap hyq_idl_cdr CLI11::CLI11)
