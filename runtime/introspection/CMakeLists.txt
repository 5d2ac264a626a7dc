# hyfcq_introspection: runtime reflection on the project's own IDL text (no Fast DDS headers).
# An IDL-subset parser builds a TypeRegistry; a CDR codec driven by it decodes payloads into
# Value trees and encodes YAML into payloads, for `hyfcq topic echo/pub` and the MCAP tools.
add_library(hyfcq_introspection
  src/idl_parser.cpp
  src/type_registry.cpp
  src/value.cpp
  src/cdr_codec.cpp
  src/yaml_format.cpp)
target_include_directories(hyfcq_introspection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyfcq_introspection PUBLIC yaml-cpp)
target_compile_features(hyfcq_introspection PUBLIC cxx_std_17)

if(HYFCQ_BUILD_TESTS)
  # The parser on edge cases, the codec on hand-built types. On the project's IDL and against
  # fastddsgen's generated types: components/topics/test (introspection_generated_test).
  hyfcq_add_gtest(NAME introspection_test
    SOURCES test/idl_parser_test.cpp test/cdr_codec_test.cpp
    LIBS hyfcq_introspection)
endif()
