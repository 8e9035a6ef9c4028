# Starting and stopping processes; DDS domain leases (runner and tests).
add_library(hyq_launcher STATIC src/process_group.cpp)
target_include_directories(hyq_launcher PUBLIC include)
