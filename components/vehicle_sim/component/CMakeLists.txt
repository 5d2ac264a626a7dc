# vehicle_sim component: DDS glue around hyfcq_vehicle_sim. It speaks PX4's uXRCE-DDS topics
# (fmu/in/..., fmu/out/...) so the actuator bridge runs unchanged against it. The NED/FRD
# conversions come from the bridge's frames library (the project's one tested place).
hyfcq_add_component(NAME vehicle_sim SOURCES vehicle_sim_component.cpp
  LIBS hyfcq_vehicle_sim hyfcq_px4 hyfcq_msg_conversions)
# Named profiles (profile: nominal) are also found in the source tree, from any working dir.
target_compile_definitions(hyfcq_component_vehicle_sim PRIVATE
  HYFCQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
