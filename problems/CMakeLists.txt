# Optimised crossings: one formulation (crossing_problem), two adapters (Ipopt, NLopt).
# nlopt.hpp is a header-only wrapper of the C library; prefer the C++ target where it is exported.
if(TARGET NLopt::nlopt_cxx)
  set(FIVEBAR_NLOPT NLopt::nlopt_cxx)
else()
  set(FIVEBAR_NLOPT NLopt::nlopt)
endif()
fivebar_library(optimize SOURCES crossing_problem.cpp ipopt_adapter.cpp nlopt_adapter.cpp optimize.cpp
  PUBLIC fivebar::planner PRIVATE PkgConfig::IPOPT ${FIVEBAR_NLOPT})
