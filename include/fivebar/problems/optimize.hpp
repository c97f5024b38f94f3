// Optimised crossings (issue 5): optimize(robot, request, options) -> OptimizeResult.
//
// Starts from the planner's closed form at the chosen degree, solves CrossingProblem with Ipopt or
// NLopt, checks the result on the 10 kHz validation grid, and tightens the grid limits and
// re-solves (warm) when the validation grid breaks a limit the optimisation grid met.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <fivebar/planner/plan.hpp>
#include "problems/crossing_problem.hpp"
#include "problems/solvers.hpp"

namespace fivebar::problems {

// Ceres-style options; every field has a documented default.
struct OptimizeOptions {
  Objective objective = Objective::torque;
  Solver solver = Solver::ipopt;
  int degree = 0;              // 0: the planner's default + 2 (3 free coefficients per axis)
  bool free_ts = false;        // also optimise t_s / t_f (outer golden-section search, see README)
  bool singular_auto = false;  // the crossing point is a variable along the Type 2 locus (request.singular ignored)
  double torque_limit = -1.0;  // N·m; < 0: the robot's control.torque_limit
  int max_iter = 300;          // solver iterations (NLopt: 20× as objective evaluations)
  double tol = 1e-6;           // solver tolerance (on the objective scaled to 1 at the start)
  int grid_intervals = 200;    // optimisation grid (constraints and quadrature) over [0, t_f]
  int max_tighten = 4;         // re-solves with tightened grid limits
  double validation_rate = 10000.0;  // Hz
  std::vector<std::pair<std::string, std::string>> ipopt_options;  // --ipopt-option K=V
};

struct OptimizeSummary {
  std::string solver;             // "ipopt" or "nlopt (SLSQP)"
  std::string objective;          // "torque", "peak", "time"
  std::string objective_unit;     // "N^2 m^2 s", "N m", "s"
  std::string status;             // solver's status of the last solve
  std::string message;            // outcome in words
  bool converged = false;
  int iterations = 0;             // summed over the solves
  int evaluations = 0;
  int solves = 0;                 // 1 + tightenings (+ the outer t_s search)
  double time_s = 0.0;            // wall time of optimize()
  int variables = 0, constraints = 0, free_coefficients = 0, degree = 0, grid_intervals = 0;
  double objective_initial = 0.0;      // closed form at `degree` (the start), on the validation grid
  double objective_final = 0.0;        // optimum, on the validation grid
  double objective_closed_form = 0.0;  // the planner's default closed form (its degree), validation grid
  int closed_form_degree = 0;
  double torque_limit = 0.0;           // N·m, the user's
  double grid_torque_limit = 0.0;      // N·m imposed on the optimisation grid (after tightening)
  // Measured on the validation grid for the result.
  double peak_tau = 0.0;               // max_i |τ_i| (N·m)
  double torque_violation = 0.0;       // max(0, peak - limit) (N·m)
  double max_cond_b = 0.0;
  int crossings = 0;
  double t_cross = 0.0, duration = 0.0;  // s
  std::string most_violated;           // on failure: the worst constraint at the last iterate
  std::vector<std::pair<std::string, std::string>> options;  // what was used (for the YAML record)
  std::string brief() const;          // one line
  std::string full_report() const;    // several lines, Ceres-like
};

struct OptimizeResult {
  enum class Outcome { ok, bad_input, failed };
  Outcome outcome = Outcome::failed;
  Error error;      // bad_input: the planner's or the options' error (input, message)
  Plan plan;        // ok: the optimised plan (request.t_cross / duration / degree updated)
  OptimizeSummary summary;
  bool ok() const { return outcome == Outcome::ok; }
};

OptimizeResult optimize(const Robot& robot, const PlanRequest& request, const OptimizeOptions& options);

}  // namespace fivebar::problems
