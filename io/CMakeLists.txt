# File formats only (README "Layout"): above model and trajectory, nothing else; yaml-cpp stays private.
fivebar_library(io SOURCES atomic_file.cpp path.cpp robot_file.cpp trajectory_file.cpp problem_file.cpp text.cpp
  yaml_out.cpp yaml_read.cpp workspace_file.cpp sha256.cpp PUBLIC fivebar::trajectory PRIVATE yaml-cpp)
# Where find_data_file() looks after $FIVEBAR_DATA_DIR and <exe>/../share/fivebar-plan: the source
# tree's data/ for a program of this build tree only, then the install prefix's data directory and
# the Debian package's (docs/library.md "Bundled data").
target_compile_definitions(fivebar_io PRIVATE
  FIVEBAR_DATA_INSTALL_DIR="${FIVEBAR_DATA_INSTALL_DIR}"
  FIVEBAR_DATA_PACKAGE_DIR="${FIVEBAR_DATA_PACKAGE_DIR}"
  FIVEBAR_BUILD_DIR="${PROJECT_BINARY_DIR}"
  FIVEBAR_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
