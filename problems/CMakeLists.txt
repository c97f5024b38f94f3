# Optimised crossings (issue 5): one formulation (crossing_problem), two adapters (Ipopt, NLopt).
add_library(fivebar_problems crossing_problem.cpp validation.cpp ipopt_adapter.cpp nlopt_adapter.cpp optimize.cpp)
target_link_libraries(fivebar_problems PUBLIC fivebar_planner PRIVATE PkgConfig::IPOPT)
# nlopt.hpp is a header-only wrapper of the C library; prefer the C++ target where it is exported.
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(fivebar_problems PRIVATE NLopt::nlopt_cxx)
else()
  target_link_libraries(fivebar_problems PRIVATE NLopt::nlopt)
endif()
