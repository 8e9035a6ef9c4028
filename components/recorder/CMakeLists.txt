# The recorder process and its libraries: the MCAP writer/reader (mcap/),
# the trace tool with its IDL/CDR decoder (trace/).
foreach(dir mcap trace)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT "components/recorder/${dir}" IN_LIST HYQ_SKIP)
    add_subdirectory(${dir})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/recorder_main.cpp)
  add_executable(hyq_recorder src/recorder_main.cpp)
  target_link_libraries(hyq_recorder PRIVATE hyq_runtime hyq_mcap CLI11::CLI11)
endif()
