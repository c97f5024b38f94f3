// fivebar-plan --optimize ...: the optimiser's options and summary (README "Optimised crossings").
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "apps/progress.hpp"
#include <fivebar/planner/plan.hpp>
#include <fivebar/problems/optimize.hpp>

namespace fivebar::cli {

struct OptimizeCli {
  std::string objective;          // empty: no optimisation (closed form)
  std::string solver = "ipopt";
  bool free_ts = false;
  bool singular_auto = false;     // --singular auto
  double torque_limit = 0.0;      // N·m, when --torque-limit is given
  int max_iter = 300;
  std::vector<std::string> ipopt_options;  // K=V
  const CLI::Option* torque_limit_option = nullptr;
};

// Registers --optimize, --solver, --free-ts, --torque-limit, --max-iter, --ipopt-option.
void add_optimize_options(CLI::App& app, OptimizeCli& o);
inline bool optimize_requested(const OptimizeCli& o) { return !o.objective.empty(); }

// The optimiser's options from the command line (the request's --degree, 0 for the optimiser's
// default), checked by validate(OptimizeOptions); throws BadInput naming the option.
problems::OptimizeOptions optimize_options(const OptimizeCli& o, const PlanRequest& request);

// The optimiser's progress through `bar`: iterations, solves, objective (in its unit), t_s point.
ProgressCallback<problems::OptimizeProgress> optimize_progress(ProgressPrinter& bar, problems::Objective objective);

// Prints the optimiser's summary (success, unless quiet) or its failure (status, message and, unless
// quiet, the full report). Returns kOk, or kSolverFailed when `failed`.
int print_optimization(const problems::OptimizeSummary& s, bool failed, bool quiet);

}  // namespace fivebar::cli
