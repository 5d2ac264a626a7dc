# hyfcq_hybrid_planner: terrestrial-aerial kinodynamic search (Alg. 1 of the HyFCQ paper), the TAN
# ("tabv") baseline and the B-spline back end. Pure library: no DDS headers. The DDS glue
# lives in component/ and is added only when HYFCQ_WITH_DDS is on.
find_package(NLopt REQUIRED)

hyfcq_add_library(NAME hyfcq_hybrid_planner
  SOURCES src/environment.cpp src/obvp.cpp src/kinodynamic_search.cpp src/bspline_optimizer.cpp
           src/trajectory_checks.cpp src/hybrid_planner.cpp
  LIBS hyfcq_common Eigen3::Eigen PRIVATE_LIBS NLopt::nlopt)

hyfcq_add_gtest(NAME planning_environment_test SOURCES test/environment_test.cpp
                LIBS hyfcq_hybrid_planner)
hyfcq_add_gtest(NAME planning_obvp_test SOURCES test/obvp_test.cpp LIBS hyfcq_hybrid_planner)
hyfcq_add_gtest(NAME planning_search_test SOURCES test/search_test.cpp LIBS hyfcq_hybrid_planner)
hyfcq_add_gtest(NAME planning_planner_test SOURCES test/planner_test.cpp LIBS hyfcq_hybrid_planner)

# Benchmark: a small CLI (no Google Benchmark fixtures needed) printing median/p95 tables.
if(HYFCQ_BUILD_BENCHMARKS)
  add_executable(planner_bench bench/planner_bench.cpp)
  target_link_libraries(planner_bench PRIVATE hyfcq_hybrid_planner)
  target_compile_definitions(planner_bench PRIVATE HYFCQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# The paper scenes from config/scenarios (the scenario loader of hyfcq_common).
hyfcq_add_gtest(NAME planning_scenarios_test SOURCES test/scenarios_test.cpp LIBS hyfcq_hybrid_planner)

if(HYFCQ_WITH_DDS)
  add_subdirectory(component)
endif()
