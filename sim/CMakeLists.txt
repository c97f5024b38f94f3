fivebar_library(sim SOURCES plant.cpp reference.cpp simulate.cpp trials.cpp PUBLIC fivebar::control fivebar::trajectory Threads::Threads)
