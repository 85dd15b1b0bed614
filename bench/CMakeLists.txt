# Benchmarks (Google Benchmark), built with -DSKELGRAPH_BUILD_BENCH=ON. Timings belong here,
# never in the tests.
find_package(benchmark REQUIRED)

add_executable(skelgraph_bench_plan bench_plan.cpp)
target_link_libraries(skelgraph_bench_plan PRIVATE skelgraph benchmark::benchmark)
skelgraph_set_warnings(skelgraph_bench_plan)

add_executable(skelgraph_bench_skeleton bench_skeleton.cpp)
target_link_libraries(skelgraph_bench_skeleton PRIVATE skelgraph benchmark::benchmark)
target_include_directories(skelgraph_bench_skeleton PRIVATE ${PROJECT_SOURCE_DIR}/src)
skelgraph_set_warnings(skelgraph_bench_skeleton)
