add_executable(bench_fivebar bench_model.cpp bench_workspace.cpp)
target_link_libraries(bench_fivebar PRIVATE fivebar_planner benchmark::benchmark)
