add_library(fivebar_planner crossing_polynomial.cpp plan.cpp generate.cpp)
target_link_libraries(fivebar_planner PUBLIC fivebar_model)
