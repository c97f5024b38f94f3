add_executable(bench_fivebar bench_model.cpp bench_readers.cpp bench_sim.cpp bench_workspace.cpp)
target_link_libraries(bench_fivebar PRIVATE fivebar::planner fivebar::sim fivebar::io benchmark::benchmark)
if(FIVEBAR_WITH_MUJOCO)
  target_sources(bench_fivebar PRIVATE bench_mujoco.cpp)  # BM_ReplayMujoco (docs/mujoco.md)
endif()

# The study behind the README's simulator table (not a benchmark; run by hand, ~1 min).
add_executable(sim_study sim_study.cpp)
target_link_libraries(sim_study PRIVATE fivebar::planner fivebar::sim fivebar::io)
add_executable(convergence_study convergence_study.cpp)
target_link_libraries(convergence_study PRIVATE fivebar::planner fivebar::sim fivebar::io)
# The crossing monitor's study (README "Crossing monitor"; ~1 min).
add_executable(monitor_study monitor_study.cpp)
target_link_libraries(monitor_study PRIVATE fivebar::planner fivebar::sim fivebar::io)
add_executable(bench_problems bench_problems.cpp)
target_link_libraries(bench_problems PRIVATE fivebar::optimize fivebar::io benchmark::benchmark)
# The robust-design study (README "Robust crossings"; scripts/robust-study.sh, ~30 min) and benchmark.
add_executable(robust_study robust_study.cpp)
target_link_libraries(robust_study PRIVATE fivebar::pipeline fivebar::io)
add_executable(bench_robust bench_robust.cpp)
target_link_libraries(bench_robust PRIVATE fivebar::pipeline fivebar::io benchmark::benchmark)
foreach(t bench_fivebar sim_study convergence_study monitor_study bench_problems robust_study bench_robust)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()
