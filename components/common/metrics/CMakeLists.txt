# hyfcq_metrics (shared library layer): the paper's tracking errors (E_ap, E_mp, E_ay, E_my) and
# mission metrics, used by mission_monitor and the experiments. Pure library: never DDS.
hyfcq_add_library(NAME hyfcq_metrics SOURCES src/tracking_metrics.cpp src/sample_summary.cpp
                  LIBS hyfcq_common Eigen3::Eigen)
hyfcq_add_gtest(NAME metrics_test SOURCES test/tracking_metrics_test.cpp test/sample_summary_test.cpp
                LIBS hyfcq_metrics)
