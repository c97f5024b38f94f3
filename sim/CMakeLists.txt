add_library(fivebar_sim reference.cpp plant.cpp simulate.cpp trials.cpp)
target_link_libraries(fivebar_sim PUBLIC fivebar_control fivebar_planner Threads::Threads)
