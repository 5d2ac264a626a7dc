# hyfcq_metrics (shared library layer): the paper's tracking errors (E_ap, E_mp, E_ay, E_my) and
# mission metrics, used by mission_monitor and the experiments. Pure library: never DDS.
add_library(hyfcq_metrics src/tracking_metrics.cpp)
target_include_directories(hyfcq_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hyfcq_metrics PUBLIC hyfcq_common Eigen3::Eigen)
hyfcq_add_gtest(NAME metrics_test SOURCES test/tracking_metrics_test.cpp LIBS hyfcq_metrics)
