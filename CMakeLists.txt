cmake_minimum_required(VERSION 3.22)
project(hyfcq VERSION 0.1.0 LANGUAGES C CXX)

include(tools/cmake/hyfcq.cmake)
hyfcq_set_build_defaults()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HYFCQ_WITH_DDS "Build the DDS runtime, IDL types, components and CLI" ON)
option(HYFCQ_BUILD_TESTS "Build unit, bus and mission tests" ON)
option(HYFCQ_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)
option(HYFCQ_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# Fuzz build (clang only; preset `fuzz`, run with tools/fuzz): the fuzz targets of tests/fuzz are
# linked with libFuzzer, the libraries under test are instrumented (ASan + UBSan + coverage) and
# the components and the other tests are not configured. OFF: the same targets are built as
# plain executables that replay their seed corpus as CTest tests.
option(HYFCQ_FUZZ "Build the tests/fuzz targets with libFuzzer (clang)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(HYFCQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

if(HYFCQ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(HYFCQ_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

if(HYFCQ_WITH_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(CLI11 REQUIRED)
  add_subdirectory(idl)
endif()
# Pure MCAP library (recording); before runtime/ so the CLI can use it.
add_subdirectory(runtime/mcap)
if(HYFCQ_WITH_DDS)
  add_subdirectory(runtime)
endif()

if(NOT HYFCQ_FUZZ)
  add_subdirectory(components)
endif()

if(NOT HYFCQ_FUZZ AND HYFCQ_BUILD_TESTS AND HYFCQ_WITH_DDS)
  add_subdirectory(tests)
endif()
# Bad-input suite: libFuzzer targets (HYFCQ_FUZZ) or seed-corpus replay tests (otherwise).
if(HYFCQ_WITH_DDS AND (HYFCQ_FUZZ OR HYFCQ_BUILD_TESTS))
  add_subdirectory(tests/fuzz)
endif()
