# hyq_mcap: MCAP writer/reader (mcap.dev specification, major version 0).
# Plain C++17, no DDS: the recorder hands it serialized CDR payloads.
add_library(hyq_mcap STATIC
  src/crc32.cpp
  src/writer.cpp
  src/reader.cpp
  src/recover.cpp)
target_include_directories(hyq_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(hyq_mcap PUBLIC cxx_std_17)
