cmake_minimum_required(VERSION 3.22)
project(hyq_line_walking LANGUAGES C CXX VERSION 0.1.0)

# One build for the whole system (docs/architecture.md, "Layout").
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
option(HYQ_WERROR "Warnings are errors (CI builds)" OFF)
if(HYQ_WERROR)
  add_compile_options(-Werror)
endif()
option(HYQ_BENCHMARKS "Build the benchmarks (test/bench)" ON)
# HYQ_SANITIZE: "address,undefined" or "thread" (CMakePresets.json, deploy/hyq check).
set(HYQ_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...)")
if(HYQ_SANITIZE)
  # GCC's maybe-uninitialized analysis misfires on sanitizer-instrumented code
  # (std::regex, std::function); the release build keeps the warning.
  add_compile_options(-fsanitize=${HYQ_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=${HYQ_SANITIZE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(urdfdom REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

enable_testing()

set(HYQ_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(HYQ_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/config)

# HYQ_SKIP: folders to leave out of this build tree (work in progress).
set(HYQ_SKIP "" CACHE STRING "Folders (;-list) left out of the build")
add_subdirectory(idl)
foreach(dir components/runtime components/launcher components/scenario components/model components/support_line components/joint_impedance
            components/recorder components/estimator components/balancer
            components/motion_generator sim test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST HYQ_SKIP)
    add_subdirectory(${dir})
  endif()
endforeach()
