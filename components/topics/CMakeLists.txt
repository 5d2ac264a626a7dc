# hyfcq_topics: hyfcq's topic table (hyfcq, PX4 and Foxglove topics and their IDL), registered
# with the runtime's topic registry when the library is loaded. Every component links it.
add_library(hyfcq_topics SHARED src/topics.cpp)
target_include_directories(hyfcq_topics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyfcq_topics PUBLIC hyfcq_runtime hyfcq_msgs)
set_property(GLOBAL APPEND PROPERTY HYFCQ_COMPONENT_LIBS hyfcq_topics)

if(HYFCQ_BUILD_TESTS)
  # The table itself, and the runtime's publish/subscribe on the table's generated types.
  hyfcq_add_gtest(NAME runtime_topics_test SOURCES test/topics_test.cpp LIBS hyfcq_topics)
  hyfcq_add_gtest(NAME runtime_bus_test NETNS SOURCES test/bus_test.cpp LIBS hyfcq_topics)

  # The introspection codec against Fast-CDR itself: the project's generated types, and extra
  # IDL exercising layouts the project IDL does not use (multi-dim arrays, char, int16, bounded
  # types, typedefs, constants, empty sequences followed by small types, ...), compiled with
  # fastddsgen like idl/.
  set(edge_idl ${PROJECT_SOURCE_DIR}/runtime/introspection/test/introspection_edge.idl)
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
  hyfcq_add_gtest(NAME introspection_generated_test
    SOURCES test/generated_roundtrip_test.cpp test/embedded_idl_test.cpp
    LIBS hyfcq_introspection hyfcq_msgs introspection_edge_types)
  target_compile_definitions(introspection_generated_test PRIVATE
    HYFCQ_INTROSPECTION_EDGE_IDL="${edge_idl}")
endif()
