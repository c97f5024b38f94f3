fivebar_library(planner SOURCES crossing_polynomial.cpp check.cpp plan.cpp generate.cpp PUBLIC fivebar::trajectory)
