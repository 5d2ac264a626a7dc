# Bad-input suite: one fuzz target per parser of untrusted or hand-written input.
#
# HYFCQ_FUZZ=ON (preset `fuzz`, clang; run with tools/fuzz): each target is a libFuzzer
# executable bin/fuzz_<name>; the libraries under test are instrumented with coverage + ASan +
# UBSan (UBSan reports abort, so the fuzzer sees them).
# HYFCQ_FUZZ=OFF: the same sources are linked with replay_main.cpp and registered as CTest
# tests fuzz_<name>_replay that feed every file of tests/fuzz/corpus/<name>/ to the target once
# (seeds and the inputs of fixed bugs), so every ctest run replays them.
set(HYFCQ_FUZZ_TARGETS fuzz_idl_parser fuzz_cdr_codec fuzz_yaml_params fuzz_yaml_loaders
    fuzz_mcap_reader)
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(fuzz_edge_idl ${CMAKE_SOURCE_DIR}/runtime/introspection/test/introspection_edge.idl)

if(HYFCQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HYFCQ_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
  endif()
  set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
  foreach(lib hyfcq_introspection hyfcq_mcap hyfcq_runtime)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
  endforeach()
  # Generated message code is not under test: no instrumentation, no debug info (build time).
  target_compile_options(hyfcq_msgs PRIVATE -g0)
  target_link_options(hyfcq_runtime PRIVATE -fsanitize=address,undefined)
endif()

function(hyfcq_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  if(HYFCQ_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  else()
    add_executable(${name} ${name}.cpp replay_main.cpp)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME ${name}_replay COMMAND ${name} ${fuzz_corpus}/${name})
    set_tests_properties(${name}_replay PROPERTIES TIMEOUT 300 LABELS fuzz)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HYFCQ_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             HYFCQ_FUZZ_EDGE_IDL="${fuzz_edge_idl}")
  target_link_libraries(${name} PRIVATE ${F_LIBS})
endfunction()

hyfcq_fuzz_target(fuzz_idl_parser LIBS hyfcq_introspection)
hyfcq_fuzz_target(fuzz_cdr_codec LIBS hyfcq_introspection hyfcq_msgs)
hyfcq_fuzz_target(fuzz_yaml_params LIBS hyfcq_runtime)
hyfcq_fuzz_target(fuzz_yaml_loaders LIBS hyfcq_runtime)
hyfcq_fuzz_target(fuzz_mcap_reader LIBS hyfcq_mcap)

# Seed corpus generator (see make_seeds.cpp); tools/fuzz also runs it with --large.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fuzz_make_seeds PRIVATE HYFCQ_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           HYFCQ_FUZZ_EDGE_IDL="${fuzz_edge_idl}")
target_link_libraries(fuzz_make_seeds PRIVATE hyfcq_introspection hyfcq_msgs hyfcq_mcap)
if(HYFCQ_FUZZ)
  target_compile_options(fuzz_make_seeds PRIVATE ${fuzz_sanitizers})
  target_link_options(fuzz_make_seeds PRIVATE ${fuzz_sanitizers})
endif()

add_custom_target(fuzz_targets DEPENDS ${HYFCQ_FUZZ_TARGETS} fuzz_make_seeds)
