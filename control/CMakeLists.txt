add_library(fivebar_control ctc.cpp)
target_link_libraries(fivebar_control PUBLIC fivebar_model)
