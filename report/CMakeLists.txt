fivebar_library(report SOURCES sim_files.cpp plan_file.cpp PUBLIC fivebar::io fivebar::sim fivebar::optimize)
