add_executable(bench_fivebar bench_model.cpp bench_sim.cpp)
target_link_libraries(bench_fivebar PRIVATE fivebar_planner fivebar_sim fivebar_io benchmark::benchmark)
