// The solver module's entry point (problems/solvers.hpp SolverModule); the only symbol it exports.
#include "problems/solvers.hpp"

extern "C" __attribute__((visibility("default"))) const fivebar::problems::SolverModule* fivebar_solver_module() {
  static const std::string identity = fivebar::problems::solver_module_identity(FIVEBAR_VERSION);
  static const fivebar::problems::SolverModule module{identity.c_str(), fivebar::problems::solve_ipopt,
                                                      fivebar::problems::solve_nlopt,
                                                      fivebar::problems::solve_bobyqa};
  return &module;
}
