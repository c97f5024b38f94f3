fivebar_library(report SOURCES sim_files.cpp optimization_yaml.cpp PUBLIC fivebar::io fivebar::sim fivebar::optimize PRIVATE yaml-cpp)
