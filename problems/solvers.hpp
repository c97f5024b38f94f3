// The two adapters of CrossingProblem: Ipopt (TNLP, exact Lagrangian Hessian by default) and NLopt
// (SLSQP). Private to the optimiser.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "problems/crossing_problem.hpp"
#include <fivebar/problems/optimize.hpp>

namespace fivebar::problems {


struct SolveReport;

struct SolverOptions {
  Solver solver = Solver::ipopt;
  int max_iter = 300;   // Ipopt iterations; NLopt objective evaluations are capped at 20× this
  double tol = 1e-6;    // Ipopt tol (acceptable_tol = 100 tol); NLopt relative tolerance on f and x
  const SolveReport* warm = nullptr;  // Ipopt: re-solve from this point and its multipliers
  bool exact_hessian = true;  // Ipopt: exact Lagrangian Hessian (second-order AutoDiff), else L-BFGS
  double constraint_tol = 1e-8;  // feasibility tolerance (Ipopt constr_viol_tol; NLopt per row)
  // Passed to Ipopt after the defaults (sb=yes, print_level=0, hessian_approximation=exact or limited-memory,
  // tol, acceptable_tol, acceptable_iter=5, obj_scaling_factor, constr_viol_tol, max_iter), so
  // they override them. Values parsed as integer, then number,
  // then string.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
};

struct SolveReport {
  bool converged = false;  // the solver reports an optimal (or acceptable) point
  bool bad_option = false; // an --ipopt-option was rejected (message says which)
  std::string status;      // solver's own status name
  std::string message;
  int iterations = 0;      // Ipopt iterations; NLopt: objective evaluations
  int evaluations = 0;     // objective evaluations
  double objective = 0.0;  // at x, on the optimisation grid
  Eigen::VectorXd x;
  // Ipopt's multipliers at x (bounds; rows indexed like CrossingProblem::row(), 0 outside the
  // working set), for a warm re-solve.
  Eigen::VectorXd z_lower, z_upper, lambda;
};

SolveReport solve_ipopt(CrossingProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options);
SolveReport solve_nlopt(CrossingProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options);
inline SolveReport solve(CrossingProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options) {
  return options.solver == Solver::ipopt ? solve_ipopt(problem, x0, options) : solve_nlopt(problem, x0, options);
}

}  // namespace fivebar::problems
