// fivebar-plan --optimize ...: the optimiser's options, run and summary (README "Optimised crossings").
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include <fivebar/planner/plan.hpp>

namespace fivebar::cli {

struct OptimizeCli {
  std::string objective;          // empty: no optimisation (closed form)
  std::string solver = "ipopt";
  bool free_ts = false;
  bool singular_auto = false;     // --singular auto
  double torque_limit = -1.0;     // N·m; < 0: the robot's torque_limit
  int max_iter = 300;
  std::vector<std::string> ipopt_options;  // K=V
};

// Registers --optimize, --solver, --free-ts, --torque-limit, --max-iter, --ipopt-option.
void add_optimize_options(CLI::App& app, OptimizeCli& o);
inline bool optimize_requested(const OptimizeCli& o) { return !o.objective.empty(); }

// Optimises from the request (its --degree, 0 for the optimiser's default); on success fills `out`
// and `yaml` (an "optimization" mapping for the YAML output) and prints the summary unless quiet.
// Returns kOk, kBadInput (bad option or request, message printed) or kSolverFailed (solver status
// and the most violated constraint printed).
int run_optimize(const OptimizeCli& o, const Robot& robot, const PlanRequest& request, bool quiet, Plan& out,
                 std::string& yaml);

}  // namespace fivebar::cli
