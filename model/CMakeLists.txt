fivebar_library(model SOURCES kinematics.cpp singularity.cpp dynamics.cpp workspace.cpp PUBLIC Eigen3::Eigen)
