fivebar_library(planner SOURCES crossing_polynomial.cpp check.cpp plan.cpp generate.cpp chain.cpp PUBLIC fivebar::trajectory)
