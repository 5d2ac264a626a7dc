# mapper component: DDS glue around hyfcq_map (plugin lib/libhyfcq_component_mapper.so and
# standalone bin/hyfcq-mapper). Built only with HYFCQ_WITH_DDS (see ../CMakeLists.txt).
hyfcq_add_component(NAME mapper SOURCES mapper_component.cpp LIBS hyfcq_map hyfcq_msg_conversions)
target_include_directories(hyfcq_component_mapper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Bus tests: lockstep containers in the test process, plus two-participant tests over DDS.
hyfcq_add_gtest(NAME mapper_bus_test NETNS SOURCES test/mapper_bus_test.cpp
  LIBS hyfcq_component_mapper hyfcq_map hyfcq_topics TIMEOUT 300)
