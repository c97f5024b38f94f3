// fivebar-plan --optimize ...: the optimiser's options and summary (README "Optimised crossings").
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "apps/progress.hpp"
#include <fivebar/planner/plan.hpp>
#include <fivebar/pipeline/robust.hpp>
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
  // --optimize robustness (README "Robust crossings"); --trials, --seed and --jobs are the batch's.
  std::string errors = "sampled", plant_profile = "ideal";
  double budget = 60.0;
  long certify_trials = 1000;
  int max_evaluations = 400;
  std::string ts_bounds, duration_bounds, cond_bounds;  // LO,HI
};
// The options that only --optimize robustness takes, and those it does not.
inline const char* const kRobustOnly[] = {"--errors", "--plant-profile", "--budget", "--certify-trials", "--max-evaluations",
                                          "--ts-bounds", "--duration-bounds", "--cond-threshold-bounds"};
inline const char* const kSolverOnly[] = {"--solver", "--max-iter", "--free-ts", "--ipopt-option", "--torque-limit"};

// Registers --optimize, --solver, --free-ts, --torque-limit, --max-iter, --ipopt-option.
void add_optimize_options(CLI::App& app, OptimizeCli& o);
inline bool optimize_requested(const OptimizeCli& o) { return !o.objective.empty(); }
inline bool robust_requested(const OptimizeCli& o) { return o.objective == "robustness"; }

// The optimiser's options from the command line (the request's --degree, 0 for the optimiser's
// default), checked by validate(OptimizeOptions); throws BadInput naming the option.
problems::OptimizeOptions optimize_options(const OptimizeCli& o, const PlanRequest& request);

// The robust design's options (the request's --degree; --trials, --seed, --jobs as given, else
// the defaults), checked by validate(RobustOptions); throws BadInput naming the option.
pipeline::RobustOptions robust_options(const CLI::App& app, const OptimizeCli& o, const PlanRequest& request, long trials,
                                       const std::string& seed, int jobs);
ProgressCallback<pipeline::RobustProgress> robust_progress(ProgressPrinter& bar);

// The optimiser's progress through `bar`: iterations, solves, objective (in its unit), t_s point.
ProgressCallback<problems::OptimizeProgress> optimize_progress(ProgressPrinter& bar, problems::Objective objective);

// Prints the optimiser's summary (success, unless quiet) or its failure (status, message and, unless
// quiet, the full report). Returns kOk, or kSolverFailed when `failed`.
int print_optimization(const problems::OptimizeSummary& s, bool failed, bool quiet);

}  // namespace fivebar::cli
