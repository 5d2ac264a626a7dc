hyfcq_add_component(NAME viz SOURCES viz_component.cpp LIBS hyfcq_map hyfcq_msg_conversions hyfcq_viz)

# Bus test: viz in a lockstep container fed a scripted map + trajectory + odometry; checks the
# four Foxglove topics and decodes them with hyfcq_introspection. Private network namespace.
if(HYFCQ_BUILD_TESTS)
  hyfcq_add_gtest(NAME viz_bus_test NETNS SOURCES test/viz_bus_test.cpp
    LIBS hyfcq_topics hyfcq_map hyfcq_msg_conversions hyfcq_introspection TIMEOUT 120)
  add_dependencies(viz_bus_test hyfcq_component_viz)
  target_compile_definitions(viz_bus_test PRIVATE HYFCQ_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
