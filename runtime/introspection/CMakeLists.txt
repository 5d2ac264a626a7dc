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
  # Extra IDL exercising layouts the project IDL does not use (multi-dim arrays, char, int16,
  # bounded types, typedefs, constants, empty sequences followed by small types, ...). It is
  # compiled with fastddsgen like idl/ so that the codec is checked against Fast-CDR itself.
  set(edge_idl ${CMAKE_CURRENT_SOURCE_DIR}/test/introspection_edge.idl)
  set(edge_out ${CMAKE_CURRENT_BINARY_DIR}/edge_gen)
  add_custom_command(
    OUTPUT ${edge_out}/introspection_edge.cxx ${edge_out}/introspection_edge.h
           ${edge_out}/introspection_edgePubSubTypes.cxx ${edge_out}/introspection_edgePubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${edge_out}
    COMMAND ${FASTDDSGEN} -typeros2 -replace -cs -d ${edge_out} ${edge_idl}
            > ${edge_out}/introspection_edge.log
    DEPENDS ${edge_idl}
    COMMENT "fastddsgen introspection_edge.idl"
    VERBATIM)
  add_library(introspection_edge_types STATIC
    ${edge_out}/introspection_edge.cxx ${edge_out}/introspection_edgePubSubTypes.cxx)
  target_include_directories(introspection_edge_types PUBLIC ${edge_out})
  target_link_libraries(introspection_edge_types PUBLIC fastrtps fastcdr)
  target_compile_options(introspection_edge_types PRIVATE -w)

  hyfcq_add_gtest(NAME introspection_test
    SOURCES test/idl_parser_test.cpp test/cdr_codec_test.cpp test/generated_roundtrip_test.cpp
    LIBS hyfcq_introspection hyfcq_msgs introspection_edge_types)
  target_compile_definitions(introspection_test PRIVATE
    HYFCQ_INTROSPECTION_EDGE_IDL="${edge_idl}")
endif()
