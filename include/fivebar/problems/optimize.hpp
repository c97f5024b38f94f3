// Optimised crossings (README "Optimised crossings"): optimize(robot, request, options) ->
// Result<Optimized, OptimizeFailure>.
//
// Starts from the planner's closed form at the chosen degree, solves one nonlinear program over the
// free coefficients with Ipopt or NLopt, checks the result with the planner's path checker
// (planner/check.hpp) with torque accounting on the 10 kHz validation grid, and tightens the grid
// limits and re-solves (warm) when the validation grid breaks a limit the optimisation grid met.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fivebar/model/progress.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/planner/plan.hpp>

namespace fivebar::problems {

enum class Objective {
  torque,  // ∫‖τ‖² dt at fixed t_f (N²·m²·s)
  peak,    // max_i,t |τ_i(t)| at fixed t_f (epigraph form), N·m
  time,    // t_f subject to the torque limit and the robot's motion limits, s
};
// "torque", "peak", "time".
const char* to_string(Objective o);
std::optional<Objective> parse_objective(std::string_view s);
// "N^2 m^2 s", "N m", "s".
const char* unit_of(Objective o);

enum class Solver { ipopt, nlopt };
// "ipopt", "nlopt".
const char* to_string(Solver s);
std::optional<Solver> parse_solver(std::string_view s);

enum class OptimizeFailure {
  ok,
  bad_input,      // a bad option, or the planner refuses the request (its field and message)
  solver_failed,  // the solver stopped without an optimum, or the optimum breaks a limit on the
                  // validation grid (summary.most_violated says which)
};
inline const char* to_string(OptimizeFailure f) {
  return f == OptimizeFailure::ok ? "ok" : f == OptimizeFailure::bad_input ? "bad_input" : "solver_failed";
}
inline std::optional<OptimizeFailure> parse_optimize_failure(std::string_view s) {
  for (OptimizeFailure f : {OptimizeFailure::ok, OptimizeFailure::bad_input, OptimizeFailure::solver_failed})
    if (s == to_string(f)) return f;
  return std::nullopt;
}

// Where the solver is (no total is known in advance): iterations summed over the solves so far
// (NLopt: objective evaluations), the solver's last objective on the optimisation grid (in
// unit_of(objective), before validation) and, with free_ts, the outer search's point.
struct OptimizeProgress {
  int iterations = 0, solves = 0;
  double objective = 0.0;
  int outer = 0, outer_total = 0;  // free_ts: t_s point `outer` of at most `outer_total`; else 0
  double seconds = 0.0;            // wall time so far
};

// Ceres-style options; every field has a documented default.
struct OptimizeOptions {
  Objective objective = Objective::torque;
  Solver solver = Solver::ipopt;
  int degree = 0;              // 0: the planner's default + 2 (3 free coefficients per axis)
  bool free_ts = false;        // also optimise t_s / t_f (outer golden-section search, see README)
  bool singular_auto = false;  // the crossing point is a variable along the Type 2 locus (request.singular ignored)
  std::optional<double> torque_limit;  // N·m, > 0; none: the robot's control.torque_limit
  int max_iter = 300;          // solver iterations, 1..100000 (NLopt: 20× as objective evaluations)
  double tol = 1e-6;           // solver tolerance (on the objective scaled to 1 at the start), (0, 1)
  int grid_intervals = 200;    // optimisation grid (constraints and quadrature) over [0, t_f], 10..5000
  int max_tighten = 4;         // re-solves with tightened grid limits
  double validation_rate = kMinGridRate;  // Hz, the path checker's grid for the result
  std::vector<std::pair<std::string, std::string>> ipopt_options;  // NAME, VALUE; solver ipopt only
  // Called from the solving thread (model/progress.hpp); the result does not depend on it.
  ProgressCallback<OptimizeProgress> progress;
};
// The range rules of the options alone (kind bad_input, field "OptimizeOptions::max_iter", ...).
// optimize() also checks them against the request (degree, criterion) and the robot (torque limit).
Result<void, OptimizeFailure> validate(const OptimizeOptions& options);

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
  // Measured on the validation grid for the result (when `measured`: the solver gave an optimum).
  bool measured = false;
  double peak_tau = 0.0;               // max_i |τ_i| (N·m)
  double torque_violation = 0.0;       // max(0, peak - limit) (N·m)
  double max_cond_b = 0.0;
  int crossings = 0;
  double t_cross = 0.0, duration = 0.0;  // s
  // Motion limits (Robot::limits, docs/limits.md), constraints for every objective: the robot's,
  // those imposed on the optimisation grid (after tightening), and when `limits_checked` the
  // validation grid's peaks of the result (PathCheck's).
  Limits limits, grid_limits;
  bool limits_checked = false;
  Vec2 peak_qd = Vec2::Zero(), peak_qdd = Vec2::Zero();  // max |q̇_i| (rad/s), max |q̈_i| (rad/s²)
  Vec2 min_range_margin = Vec2::Zero();                  // rad inside the range (∞ without one)
  double peak_speed = 0.0;                               // max |ẋ| (m/s)
  std::string most_violated;           // on failure: the worst constraint at the last iterate
  std::vector<std::pair<std::string, std::string>> options;  // what was used (for the YAML record)
  std::string brief() const;          // one line
  std::string full_report() const;    // several lines, Ceres-like
};

struct Optimized {
  Plan plan;                // the optimised plan (request.t_cross / duration / degree updated)
  OptimizeSummary summary;  // also filled on failure: what the solver did and why it stopped
};

Result<Optimized, OptimizeFailure> optimize(const Robot& robot, const PlanRequest& request,
                                            const OptimizeOptions& options, const PlanOptions& plan_options = {});

}  // namespace fivebar::problems
