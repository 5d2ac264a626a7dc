# Fault tests of the whole stack (issue 8): composed lockstep missions of config/systems/sim.yaml
# under seeded fault hooks, component freezes and bad inputs. Campaign as data:
# config/faults/ci.yaml.
if(TARGET hyfcq_component_mode_manager AND TARGET hyfcq_component_hybrid_planner)
  hyfcq_add_gtest(NAME fault_test NETNS TIMEOUT 600 SOURCES fault_test.cpp LIBS hyfcq_runtime)
  if(TARGET fault_test)
    add_dependencies(fault_test hyfcq_component_vehicle_sim hyfcq_component_actuator_bridge
      hyfcq_component_mapper hyfcq_component_hybrid_planner hyfcq_component_mode_manager
      hyfcq_component_ground_tracker hyfcq_component_aerial_tracker
      hyfcq_component_goal_sequencer hyfcq_component_mission_monitor)
  endif()
endif()
