# Fuzz harnesses of the readers (README "Bad input"). With clang and FIVEBAR_FUZZ, libFuzzer
# targets fuzz_<name> (scripts/fuzz.sh runs them); with any compiler, replay_<name> runs a harness
# over its regression inputs and seed corpus as a CTest entry.
set(FIVEBAR_FUZZ_HARNESSES robot trajectory problems)
foreach(h ${FIVEBAR_FUZZ_HARNESSES})
  add_executable(replay_${h} fuzz_${h}.cpp replay_main.cpp)
  target_link_libraries(replay_${h} PRIVATE fivebar::io)
  if(FIVEBAR_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_libraries(fuzz_${h} PRIVATE fivebar::io)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
add_test(NAME fuzz_regressions_robot COMMAND replay_robot ${CMAKE_CURRENT_SOURCE_DIR}/regressions/robot ${PROJECT_SOURCE_DIR}/tests/data ${PROJECT_SOURCE_DIR}/data)
add_test(NAME fuzz_regressions_trajectory COMMAND replay_trajectory ${CMAKE_CURRENT_SOURCE_DIR}/regressions/trajectory)
add_test(NAME fuzz_regressions_problems COMMAND replay_problems ${CMAKE_CURRENT_SOURCE_DIR}/regressions/problems ${PROJECT_SOURCE_DIR}/tests/data/problems)
