# hyfcq_mcap: MCAP writer/reader/recovery (pure: no DDS headers). Builds as a subdirectory of
# hyfcq or standalone: cmake -S runtime/mcap -B build-mcap
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(hyfcq_mcap LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  add_compile_options(-Wall -Wextra)
  option(HYFCQ_BUILD_TESTS "Build unit tests" ON)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../../tools/cmake/hyfcq.cmake)
  if(HYFCQ_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
  endif()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

add_library(hyfcq_mcap
  src/writer.cpp
  src/reader.cpp
  src/tools.cpp
)
target_include_directories(hyfcq_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyfcq_mcap PUBLIC PkgConfig::ZSTD ZLIB::ZLIB)

hyfcq_add_gtest(NAME mcap_roundtrip_test SOURCES test/roundtrip_test.cpp LIBS hyfcq_mcap)
hyfcq_add_gtest(NAME mcap_corruption_test SOURCES test/corruption_test.cpp LIBS hyfcq_mcap)
hyfcq_add_gtest(NAME mcap_spec_check_test SOURCES test/spec_check_test.cpp LIBS hyfcq_mcap)
