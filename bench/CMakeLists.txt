add_executable(bench_fivebar bench_model.cpp)
target_link_libraries(bench_fivebar PRIVATE fivebar_planner benchmark::benchmark)
