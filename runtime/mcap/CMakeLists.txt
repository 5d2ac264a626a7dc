# hyfcq_mcap: MCAP writer/reader/recovery (pure: no DDS headers). Builds as a subdirectory of
# hyfcq or standalone: cmake -S runtime/mcap -B build-mcap
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(hyfcq_mcap LANGUAGES C CXX)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../../tools/cmake/hyfcq.cmake)
  hyfcq_set_build_defaults()
  option(HYFCQ_BUILD_TESTS "Build unit tests" ON)
  if(HYFCQ_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
  endif()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

hyfcq_add_library(NAME hyfcq_mcap
  SOURCES src/writer.cpp src/reader.cpp src/tools.cpp
  LIBS PkgConfig::ZSTD ZLIB::ZLIB
  TESTS mcap_roundtrip_test test/roundtrip_test.cpp
    mcap_corruption_test test/corruption_test.cpp
    mcap_spec_check_test test/spec_check_test.cpp)
