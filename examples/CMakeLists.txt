# Small programs using the fivebar library (README "Using the library"). Built by the default build
# against the targets of this tree, and by tests/test_install.sh as an out-of-tree consumer of the
# installed package: this file is that consumer's CMakeLists.txt.
cmake_minimum_required(VERSION 3.20)
project(fivebar_examples LANGUAGES CXX)
if(NOT TARGET fivebar::planner)
  find_package(fivebar 0.1 REQUIRED COMPONENTS planner control sim io)
endif()

# Load a robot file, plan the bundled crossing, sample it, replay it in closed loop, print the verdict.
add_executable(plan_and_simulate plan_and_simulate.cpp)
target_link_libraries(plan_and_simulate PRIVATE fivebar::planner fivebar::sim fivebar::io)

# A 250 Hz control loop calling the multi-model law on measured joints, without allocation.
# Links no file format and no solver: neither yaml-cpp, Ipopt nor NLopt.
add_executable(embed_controller embed_controller.cpp)
target_link_libraries(embed_controller PRIVATE fivebar::planner fivebar::control fivebar::sim)

# A 250 Hz controller fed by a planned CSV or YAML (README "Hand-off to a controller"): row k at
# tick k, a joint PD around the feedforward with its own friction compensation, on the plant.
add_executable(handoff_controller handoff_controller.cpp)
target_link_libraries(handoff_controller PRIVATE fivebar::io fivebar::sim)
