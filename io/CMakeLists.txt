add_library(fivebar_io robot_file.cpp trajectory_file.cpp problem_file.cpp text.cpp yaml_emit.cpp yaml_read.cpp sim_files.cpp
  workspace_file.cpp optimization_yaml.cpp)
target_link_libraries(fivebar_io PUBLIC fivebar_model fivebar_planner fivebar_sim fivebar_problems PRIVATE yaml-cpp)
# Where find_data_file() looks after $FIVEBAR_DATA_DIR and <exe>/../share/fivebar-plan.
target_compile_definitions(fivebar_io PRIVATE
  FIVEBAR_DATA_INSTALL_DIR="${FIVEBAR_DATA_INSTALL_DIR}"
  FIVEBAR_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
