# The blocks of the optimiser's record use only the fields of OptimizeSummary (a struct in
# <fivebar/problems/optimize.hpp>), no function of it: the report links no solver, so the simulator,
# which writes reports, loads neither Ipopt nor NLopt (tests/test_install.sh checks fivebar-sim).
fivebar_library(report SOURCES sim_files.cpp plan_file.cpp PUBLIC fivebar::io fivebar::sim fivebar::planner)
