# Optimised crossings: one formulation (crossing_problem), two adapters (Ipopt, NLopt).
# The adapters are a module loaded on first use (problems/solvers.hpp), installed in
# <libdir>/fivebar-plan/ and found from the program's own path: tools that do not optimise load no
# solver library, and fivebar::optimize needs neither Ipopt nor NLopt to link against.
# nlopt.hpp is a header-only wrapper of the C library; prefer the C++ target where it is exported.
if(TARGET NLopt::nlopt_cxx)
  set(FIVEBAR_NLOPT NLopt::nlopt_cxx)
else()
  set(FIVEBAR_NLOPT NLopt::nlopt)
endif()
set(FIVEBAR_SOLVER_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/fivebar-plan)
add_library(fivebar_solvers MODULE ipopt_adapter.cpp nlopt_adapter.cpp solver_module_entry.cpp)
set_target_properties(fivebar_solvers PROPERTIES PREFIX "" OUTPUT_NAME fivebar-solvers
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${FIVEBAR_SOLVER_MODULE_DIR})
target_include_directories(fivebar_solvers PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR})
target_compile_features(fivebar_solvers PRIVATE cxx_std_17)
target_compile_definitions(fivebar_solvers PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
# Self-contained: every symbol from its own libraries, none from the program.
target_link_options(fivebar_solvers PRIVATE -Wl,-z,defs)
target_link_libraries(fivebar_solvers PRIVATE Eigen3::Eigen PkgConfig::IPOPT ${FIVEBAR_NLOPT})
install(TARGETS fivebar_solvers LIBRARY DESTINATION ${FIVEBAR_SOLVER_MODULE_DIR})

fivebar_library(optimize SOURCES crossing_problem.cpp design.cpp optimize.cpp solver_module.cpp
  PUBLIC fivebar::planner PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(fivebar_optimize fivebar_solvers)
# Build-tree programs are one directory below the build directory, as the tools are below the
# prefix in bin/: the same relative path finds the module in both.
file(RELATIVE_PATH fivebar_solver_module_relative /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${FIVEBAR_SOLVER_MODULE_DIR}/fivebar-solvers.so)
set_source_files_properties(solver_module.cpp PROPERTIES COMPILE_DEFINITIONS
  "FIVEBAR_SOLVER_MODULE_RELATIVE=\"${fivebar_solver_module_relative}\";FIVEBAR_SOLVER_MODULE_INSTALLED=\"${CMAKE_INSTALL_FULL_LIBDIR}/fivebar-plan/fivebar-solvers.so\";FIVEBAR_SOLVER_MODULE_PACKAGED=\"${FIVEBAR_PACKAGE_PREFIX}/${FIVEBAR_SOLVER_MODULE_DIR}/fivebar-solvers.so\"")
target_compile_definitions(fivebar_optimize PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
