add_library(fivebar_model kinematics.cpp singularity.cpp dynamics.cpp workspace.cpp)
target_include_directories(fivebar_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fivebar_model PUBLIC Eigen3::Eigen)
