# --version: the version, the git commit (at build time, "unknown" outside git) and the optional
# parts this build found (cmake/fivebar_build_info.cmake writes the header).
if(FIVEBAR_WITH_MUJOCO)
  set(fivebar_parts "built with MuJoCo ${mujoco_VERSION} (fivebar-sim --engine mujoco)")
else()
  set(fivebar_parts "built without MuJoCo (fivebar-sim --engine native only)")
endif()
string(APPEND fivebar_parts "; solver module fivebar-solvers.so: Ipopt ${IPOPT_VERSION}, NLopt ${NLopt_VERSION}")
set(fivebar_build_info ${CMAKE_CURRENT_BINARY_DIR}/generated/fivebar_build_info.hpp)
add_custom_target(fivebar_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${fivebar_build_info}
          -DVERSION=${PROJECT_VERSION} "-DPARTS=${fivebar_parts}" -P ${PROJECT_SOURCE_DIR}/cmake/fivebar_build_info.cmake
  BYPRODUCTS ${fivebar_build_info} VERBATIM)

add_executable(fivebar-plan fivebar-plan.cpp workspace_cli.cpp batch_cli.cpp optimize_cli.cpp)
target_link_libraries(fivebar-plan PRIVATE fivebar::pipeline CLI11::CLI11)
target_include_directories(fivebar-plan PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(fivebar-plan fivebar_build_info)
target_compile_definitions(fivebar-plan PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
install(TARGETS fivebar-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(fivebar-sim fivebar-sim.cpp)
target_link_libraries(fivebar-sim PRIVATE fivebar::report fivebar::io fivebar::sim CLI11::CLI11)
# Only the shared libraries a tool uses are loaded: fivebar-sim needs no solver.
target_link_options(fivebar-sim PRIVATE -Wl,--as-needed)
target_include_directories(fivebar-sim PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(fivebar-sim fivebar_build_info)
target_compile_definitions(fivebar-sim PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
install(TARGETS fivebar-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
