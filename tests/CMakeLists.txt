include(GoogleTest)
function(fivebar_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FIVEBAR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FIVEBAR_BUNDLED_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

fivebar_test(test_model SOURCES test_kinematics.cpp test_dynamics.cpp test_singularity.cpp LIBS fivebar_model)
fivebar_test(test_io SOURCES test_robot_file.cpp LIBS fivebar_io)
fivebar_test(test_planner SOURCES test_planner.cpp LIBS fivebar_planner fivebar_io)
fivebar_test(test_trajectory_io SOURCES test_trajectory_io.cpp LIBS fivebar_io)
add_test(NAME cli_fivebar_plan COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:fivebar-plan>)
fivebar_test(test_problems SOURCES test_problems.cpp LIBS fivebar_problems fivebar_io)
add_test(NAME cli_fivebar_plan_optimize COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_optimize_cli.sh $<TARGET_FILE:fivebar-plan>)
