// The two solver adapters: Ipopt (TNLP, exact Lagrangian Hessian by default) and NLopt (SLSQP), in
// the solver module that solve() loads on first use (README "Installed files"), so that a tool
// which never optimises never loads Ipopt, MUMPS, BLAS or NLopt. The module sees the problem only
// through the virtual interface Nlp and so needs no symbol of the program. Private to the optimiser.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include <fivebar/problems/optimize.hpp>

namespace fivebar::problems {

// A constraint row g_l ≤ g(x) ≤ g_u; kind says what it is for the messages.
// joint_velocity .. task_speed: the robot's motion limits (docs/limits.md); task_speed stays last
// (CrossingProblem::screen sizes a table of kinds by it).
enum class ConstraintKind {
  torque, peak_upper, peak_lower, clearance, crossing,
  joint_velocity, joint_acceleration, joint_range, task_speed,
};
struct ConstraintInfo {
  ConstraintKind kind;
  int point = 0;  // grid index
  int joint = 0;  // 0/1 for torque, clearance and the joint limits
  double lower = 0, upper = 0;
};

// What the adapters call (CrossingProblem, problems/crossing_problem.hpp, documents each).
class Nlp {
 public:
  virtual ~Nlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;  // the working set
  virtual const ConstraintInfo& constraint(int r) const = 0;
  virtual int num_rows() const = 0;
  virtual int global_row(int r) const = 0;
  virtual void bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const = 0;
  virtual bool objective(const double* x, double& f) = 0;
  virtual bool gradient(const double* x, double* g) = 0;
  virtual bool constraints(const double* x, double* g) = 0;
  virtual bool jacobian(const double* x, double* jac) = 0;
  virtual bool hessian(const double* x, double obj_factor, const double* lambda, double* lower) = 0;
  virtual double objective_scale() const = 0;
  virtual double working_set_violation(const double* x) = 0;
};

struct SolveReport;

// A bounded black box for the derivative-free solver (problems/design.hpp minimize_in_box).
class BlackBox {
 public:
  virtual ~BlackBox() = default;
  virtual double value(const double* x) = 0;  // finite; may throw nothing
};
struct BoxSolverOptions {
  double max_seconds = 60.0;   // wall time of the solve
  int max_evaluations = 1000;
  double x_tolerance = 1e-3;   // absolute, on x (the caller scales x to the unit box)
  double initial_step = 0.1;   // BOBYQA's initial trust-region radius, in x
};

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
  // Progress only: called after each Ipopt iteration or NLopt objective evaluation with the count
  // so far in this solve and the objective (unscaled), on the solving thread. A plain function and
  // context, like the rest of the table the module is called through.
  void (*on_iteration)(void* context, int iteration, double objective) = nullptr;
  void* on_iteration_context = nullptr;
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
  bool unavailable = false;  // the solver module could not be loaded (message names the file)
};

// In the module (ipopt_adapter.cpp, nlopt_adapter.cpp).
SolveReport solve_ipopt(Nlp& problem, const Eigen::VectorXd& x0, const SolverOptions& options);
SolveReport solve_nlopt(Nlp& problem, const Eigen::VectorXd& x0, const SolverOptions& options);
// NLopt's BOBYQA on lower ≤ x ≤ upper (converged: XTOL or FTOL reached, not the time or count).
SolveReport solve_bobyqa(BlackBox& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const BoxSolverOptions& options);

// The module's one entry point, fivebar_solver_module(): its build identity (checked against the
// program's, which must match exactly: the two share these types) and the two adapters.
struct SolverModule {
  const char* identity;
  SolveReport (*ipopt)(Nlp&, const Eigen::VectorXd&, const SolverOptions&);
  SolveReport (*nlopt)(Nlp&, const Eigen::VectorXd&, const SolverOptions&);
  SolveReport (*bobyqa)(BlackBox&, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                        const BoxSolverOptions&);
};
// The version (FIVEBAR_VERSION) and the sizes of the shared types, compiled on both sides.
inline std::string solver_module_identity(const char* version) {
  return std::string("fivebar-plan ") + version + " solver module (" + std::to_string(sizeof(SolveReport)) + ", " +
         std::to_string(sizeof(SolverOptions)) + ", " + std::to_string(sizeof(ConstraintInfo)) + ", " + std::to_string(sizeof(BoxSolverOptions)) + ", " +
         std::to_string(sizeof(SolverModule)) + ")";
}

// Loads the module on first use (solver_module.cpp: beside the program at
// <exe>/<bin-to-lib>/fivebar-plan/, else the configured install directory), then solves.
SolveReport solve(Nlp& problem, const Eigen::VectorXd& x0, const SolverOptions& options);
SolveReport solve_box(BlackBox& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                      const BoxSolverOptions& options);

}  // namespace fivebar::problems
