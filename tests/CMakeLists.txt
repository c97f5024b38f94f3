include(GoogleTest)
function(fivebar_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FIVEBAR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FIVEBAR_BUNDLED_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

fivebar_test(test_model SOURCES test_kinematics.cpp test_dynamics.cpp test_singularity.cpp test_workspace.cpp LIBS fivebar::model)
fivebar_test(test_io SOURCES test_robot_file.cpp LIBS fivebar::io)
fivebar_test(test_planner SOURCES test_planner.cpp LIBS fivebar::planner fivebar::io)
fivebar_test(test_limits SOURCES test_limits.cpp LIBS fivebar::planner fivebar::io)
fivebar_test(test_trajectory_io SOURCES test_trajectory_io.cpp LIBS fivebar::io fivebar::report)
add_test(NAME cli_fivebar_plan COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:fivebar-plan>)
fivebar_test(test_sim SOURCES test_sim.cpp LIBS fivebar::sim fivebar::planner fivebar::io)
fivebar_test(test_monitor SOURCES test_monitor.cpp LIBS fivebar::sim fivebar::planner fivebar::control fivebar::io)
# Chains of crossings (docs/chains.md) and their command line, with the fivebar-sim replay.
fivebar_test(test_chain SOURCES test_chain.cpp LIBS fivebar::sim fivebar::planner fivebar::io)
add_test(NAME cli_fivebar_plan_chain COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_chain.sh
  $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim> ${PROJECT_SOURCE_DIR}/data)
add_test(NAME cli_fivebar_sim COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_sim.sh
  $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim> ${PROJECT_SOURCE_DIR}/data)
add_test(NAME cli_workspace COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_workspace_cli.sh $<TARGET_FILE:fivebar-plan>)
add_test(NAME plots_figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.sh $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim> figures)
add_test(NAME plots_errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.sh $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim> errors)
add_test(NAME robustness_curves COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_robustness.sh $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim>)
fivebar_test(test_problem_file SOURCES test_problem_file.cpp LIBS fivebar::pipeline)
add_test(NAME cli_batch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_batch.sh $<TARGET_FILE:fivebar-plan> ${PROJECT_SOURCE_DIR}/data)
# Chains of crossings in batch problem files (README "Problem files").
add_test(NAME cli_batch_chain COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_batch_chain.sh
  $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim> ${PROJECT_SOURCE_DIR}/data)
add_test(NAME cli_limits COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_limits.sh $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim> ${PROJECT_SOURCE_DIR}/data)
fivebar_test(test_problems SOURCES test_problems.cpp LIBS fivebar::optimize fivebar::io)
fivebar_test(test_optimize_limits SOURCES test_optimize_limits.cpp LIBS fivebar::optimize fivebar::io)
fivebar_test(test_robust SOURCES test_robust.cpp LIBS fivebar::pipeline fivebar::io)
add_test(NAME cli_fivebar_plan_optimize COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_optimize_cli.sh $<TARGET_FILE:fivebar-plan>)
add_test(NAME cli_robust COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_robust.sh $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim>)
# The installed package and an out-of-tree consumer (~30 s). Sanitizer builds are not installed.
if(NOT FIVEBAR_SANITIZE)
  add_test(NAME install_and_consume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
else()
  message(STATUS "fivebar: install_and_consume is skipped in the sanitizer build (the package is installed from a plain build)")
endif()
# Layers include in one direction only (README "Layout"); the checker's own planted violations.
add_test(NAME check_layers COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME check_layers_self_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test)
# Hostile input, table-driven (README "Bad input"): exit codes, messages, files left alone.
add_test(NAME cli_hostile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hostile.sh $<TARGET_FILE:fivebar-plan>
  $<TARGET_FILE:fivebar-sim> ${PROJECT_SOURCE_DIR}/data)
# The MuJoCo engine against the native plant (docs/mujoco.md); its engine tests skip, saying so,
# in a build without MuJoCo.
fivebar_test(test_mujoco SOURCES test_mujoco.cpp LIBS fivebar::sim fivebar::planner fivebar::io)
# The hand-off recipes (README "Hand-off to a controller"): examples/handoff_controller.cpp and
# examples/handoff.py on a freshly planned CSV; the Python one skips without python3-pandas.
if(FIVEBAR_BUILD_EXAMPLES)
  add_test(NAME handoff_controller COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_handoff.sh cpp
    $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:handoff_controller>)
endif()
add_test(NAME handoff_python COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_handoff.sh python
  $<TARGET_FILE:fivebar-plan> ${PROJECT_SOURCE_DIR})
set_tests_properties(handoff_python PROPERTIES SKIP_RETURN_CODE 77)
# The tools' progress line (apps/progress.hpp) and the progress of long jobs on the command line.
fivebar_test(test_progress SOURCES test_progress.cpp LIBS fivebar::model)
add_test(NAME cli_progress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_progress.sh $<TARGET_FILE:fivebar-plan>
  $<TARGET_FILE:fivebar-sim> ${PROJECT_SOURCE_DIR}/scripts)
# --- The front page and the package (issue 30) ---
# README: at most 300 lines, every relative link of README.md and docs/ resolves, the quick-start
# output block is what the example prints, the 60-second tour runs as written.
add_test(NAME readme COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_readme.sh ${PROJECT_SOURCE_DIR}
  $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim>)
# An independent plant with exact stick-slip friction (issue 28): its physics, and the product's
# plant against it in closed loop (bench/plant_agreement is the full study).
fivebar_test(test_independent_plant SOURCES test_independent_plant.cpp independent_plant.cpp
  LIBS fivebar::sim fivebar::planner fivebar::io)
# Bash completion: every option of --help, files by extension, the values of every enumeration.
add_test(NAME completion COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_completion.sh ${PROJECT_SOURCE_DIR}/completions/fivebar.bash
  $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim>)
# Man pages from help2man: every option of --help, EXAMPLES and EXIT STATUS.
if(TARGET fivebar_man)
  add_test(NAME man_pages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_man.sh ${PROJECT_BINARY_DIR}/man
    $<TARGET_FILE:fivebar-plan> $<TARGET_FILE:fivebar-sim>)
endif()
# The Debian packages: cpack -G DEB, dpkg-deb -x, the unpacked tools, a find_package and a
# pkg-config consumer, lintian. Sanitizer builds are not packaged.
if(NOT FIVEBAR_SANITIZE AND TARGET fivebar_man)
  add_test(NAME debian_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(debian_package PROPERTIES TIMEOUT 600)
endif()
