fivebar_library(trajectory SOURCES polynomial.cpp trajectory.cpp PUBLIC fivebar::model)
