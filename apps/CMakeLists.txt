add_executable(fivebar-plan fivebar-plan.cpp workspace_cli.cpp batch_cli.cpp optimize_cli.cpp)
target_link_libraries(fivebar-plan PRIVATE fivebar::pipeline CLI11::CLI11)
target_include_directories(fivebar-plan PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fivebar-plan PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
install(TARGETS fivebar-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(fivebar-sim fivebar-sim.cpp)
target_link_libraries(fivebar-sim PRIVATE fivebar::report fivebar::io fivebar::sim CLI11::CLI11)
# Only the shared libraries a tool uses are loaded: fivebar-sim needs no solver.
target_link_options(fivebar-sim PRIVATE -Wl,--as-needed)
target_include_directories(fivebar-sim PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fivebar-sim PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
install(TARGETS fivebar-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
