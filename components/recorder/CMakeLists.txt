# The recorder process and its libraries: the MCAP writer/reader (mcap/),
# the trace tool with its IDL/CDR decoder (trace/).
foreach(dir mcap trace)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT "components/recorder/${dir}" IN_LIST HYQ_SKIP)
    add_subdirectory(${dir})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/recorder_main.cpp)
  add_executable(hyq_recorder src/recorder_main.cpp src/recorder_app.cpp)
  target_link_libraries(hyq_recorder PRIVATE hyq_runtime hyq_mcap CLI11::CLI11)
endif()

# hyq_plot: the paper's figures from a trace (Debian's python3-matplotlib), beside hyq_trace.
configure_file(plot/hyq_plot.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hyq_plot COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
