fivebar_library(model SOURCES robot.cpp kinematics.cpp singularity.cpp dynamics.cpp workspace.cpp PUBLIC Eigen3::Eigen)
