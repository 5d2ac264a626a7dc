# Project-wide CMake helpers.
#
# hyfcq_add_gtest(NAME name SOURCES ... [LIBS ...] [NETNS] [TIMEOUT s] [LABELS ...])
#   Builds a GoogleTest executable and registers it with CTest. NETNS runs it inside a
#   private network namespace (tools/netns-run) so nothing it opens can leave loopback; such
#   tests also get a unique DDS domain id through HYFCQ_DOMAIN_ID. Every test may include the
#   shared test helpers of tests/support/ as "support/<file>.hpp" (namespace hyfcq::testing).
# hyfcq_add_benchmark(NAME name SOURCES ... [LIBS ...])
#   Builds a Google Benchmark executable into bin/ (not a test).
# hyfcq_add_library(NAME hyfcq_x SOURCES ... [LIBS ...] [PRIVATE_LIBS ...]
#                   [TESTS test_name test_source ...] [BENCHMARKS bench_name bench_source ...])
#   Builds a component's (or the shared layer's) library: its public headers are the folder's
#   include/ (include/hyfcq/x/*.hpp), LIBS are linked publicly, PRIVATE_LIBS privately.
#   TESTS and BENCHMARKS take name/source pairs: each pair is one hyfcq_add_gtest (or
#   hyfcq_add_benchmark) of that one source file, linked with the library only.
# hyfcq_set_build_defaults()
#   The compiler settings of every hyfcq build (the whole tree, or runtime/mcap standalone):
#   C++17 without extensions, position-independent code, Release unless a build type is given,
#   -Wall -Wextra. A macro, so that the settings land in the calling directory's scope.

set(HYFCQ_NETNS_RUN ${CMAKE_CURRENT_LIST_DIR}/../netns-run CACHE INTERNAL "")
set(HYFCQ_TESTS_DIR ${CMAKE_CURRENT_LIST_DIR}/../../tests CACHE INTERNAL "")
set_property(GLOBAL PROPERTY HYFCQ_NEXT_DOMAIN_ID 10)

macro(hyfcq_set_build_defaults)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  add_compile_options(-Wall -Wextra)
endmacro()

function(hyfcq_next_domain_id out_var)
  get_property(id GLOBAL PROPERTY HYFCQ_NEXT_DOMAIN_ID)
  math(EXPR next "${id} + 1")
  if(next GREATER 230)
    set(next 10)
  endif()
  set_property(GLOBAL PROPERTY HYFCQ_NEXT_DOMAIN_ID ${next})
  set(${out_var} ${id} PARENT_SCOPE)
endfunction()

function(hyfcq_add_gtest)
  if(NOT HYFCQ_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "NETNS" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${T_NAME} PRIVATE ${HYFCQ_TESTS_DIR})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(T_NETNS)
    add_test(NAME ${T_NAME} COMMAND ${HYFCQ_NETNS_RUN} $<TARGET_FILE:${T_NAME}> ${T_ARGS})
    hyfcq_next_domain_id(domain)
    set_property(TEST ${T_NAME} APPEND PROPERTY ENVIRONMENT "HYFCQ_DOMAIN_ID=${domain}")
    set_property(TEST ${T_NAME} APPEND PROPERTY LABELS netns)
  else()
    add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${T_ARGS})
  endif()
  set_property(TEST ${T_NAME} APPEND PROPERTY ENVIRONMENT
    "HYFCQ_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "HYFCQ_BINARY_DIR=${CMAKE_BINARY_DIR}")
  if(T_TIMEOUT)
    set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT})
  else()
    set_tests_properties(${T_NAME} PROPERTIES TIMEOUT 300)
  endif()
  if(T_LABELS)
    set_property(TEST ${T_NAME} APPEND PROPERTY LABELS ${T_LABELS})
  endif()
endfunction()

function(hyfcq_add_benchmark)
  if(NOT HYFCQ_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark)
endfunction()

# Calls `adder` (hyfcq_add_gtest or hyfcq_add_benchmark) once per name/source pair of ARGN, each
# executable built from its one source and linked with `lib`.
function(hyfcq_add_per_source adder lib)
  set(pairs ${ARGN})
  while(pairs)
    list(POP_FRONT pairs exe_name exe_source)
    if(NOT exe_source)
      message(FATAL_ERROR "${adder} for ${lib}: '${exe_name}' has no source file")
    endif()
    cmake_language(CALL ${adder} NAME ${exe_name} SOURCES ${exe_source} LIBS ${lib})
  endwhile()
endfunction()

function(hyfcq_add_library)
  cmake_parse_arguments(L "" "NAME" "SOURCES;LIBS;PRIVATE_LIBS;TESTS;BENCHMARKS" ${ARGN})
  add_library(${L_NAME} ${L_SOURCES})
  target_include_directories(${L_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${L_NAME} PUBLIC ${L_LIBS})
  if(L_PRIVATE_LIBS)
    target_link_libraries(${L_NAME} PRIVATE ${L_PRIVATE_LIBS})
  endif()
  hyfcq_add_per_source(hyfcq_add_gtest ${L_NAME} ${L_TESTS})
  hyfcq_add_per_source(hyfcq_add_benchmark ${L_NAME} ${L_BENCHMARKS})
endfunction()
