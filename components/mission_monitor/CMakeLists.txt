# mission_monitor: records the mission for the demo and the experiments (progress lines,
# summary, metrics JSON, CSV for plots) and the goal sequencer. The metrics themselves are the
# shared library hyfcq_metrics (components/common/metrics).
if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
