hyfcq_add_component(NAME mission_monitor SOURCES mission_monitor.cpp
  LIBS hyfcq_metrics hyfcq_msg_conversions)
hyfcq_add_component(NAME goal_sequencer SOURCES goal_sequencer.cpp LIBS hyfcq_msg_conversions)
