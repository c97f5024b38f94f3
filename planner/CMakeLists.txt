fivebar_library(planner SOURCES crossing_polynomial.cpp plan.cpp generate.cpp PUBLIC fivebar::model)
