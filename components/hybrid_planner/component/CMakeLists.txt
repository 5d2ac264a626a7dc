hyfcq_add_component(NAME hybrid_planner SOURCES hybrid_planner_component.cpp
  LIBS hyfcq_hybrid_planner hyfcq_map hyfcq_msg_conversions)
if(HYFCQ_BUILD_TESTS)
  hyfcq_add_gtest(NAME hybrid_planner_bus_test NETNS TIMEOUT 300
    SOURCES test/hybrid_planner_bus_test.cpp LIBS hyfcq_topics hyfcq_msg_conversions hyfcq_map)
  add_dependencies(hybrid_planner_bus_test hyfcq_component_mapper hyfcq_component_hybrid_planner)
endif()
