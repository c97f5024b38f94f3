#include "apps/optimize_cli.hpp"

#include <iostream>

#include "apps/cli_common.hpp"

namespace fivebar::cli {

void add_optimize_options(CLI::App& app, OptimizeCli& o) {
  app.add_option("--optimize", o.objective,
                 "optimise the free coefficients: torque (min ∫|tau|² dt), peak (min max |tau_i|), time (min t_f "
                 "under the torque limit)");
  app.add_option("--solver", o.solver, "ipopt or nlopt (SLSQP)")->capture_default_str();
  app.add_flag("--free-ts", o.free_ts, "also optimise the crossing time t_s (outer search over t_s / t_f)");
  o.torque_limit_option =
      app.add_option("--torque-limit", o.torque_limit, "torque limit per actuator (N·m; default: the robot's)");
  app.add_option("--max-iter", o.max_iter, "solver iterations")->capture_default_str();
  app.add_option("--ipopt-option", o.ipopt_options, "Ipopt option NAME=VALUE (repeatable)");
}

problems::OptimizeOptions optimize_options(const OptimizeCli& o, const PlanRequest& request) {
  using namespace problems;
  OptimizeOptions opt;
  if (const std::optional<Objective> ob = parse_objective(o.objective)) opt.objective = *ob;
  else throw BadInput{"--optimize", "'" + o.objective + "' is not one of torque, peak, time"};
  if (const std::optional<Solver> sv = parse_solver(o.solver)) opt.solver = *sv;
  else throw BadInput{"--solver", "'" + o.solver + "' is not one of ipopt, nlopt"};
  for (const std::string& kv : o.ipopt_options) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
      throw BadInput{"--ipopt-option", "'" + kv + "' is not NAME=VALUE"};
    opt.ipopt_options.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
  }
  opt.degree = request.degree;
  opt.free_ts = o.free_ts;
  opt.singular_auto = o.singular_auto;
  if (o.torque_limit_option && o.torque_limit_option->count() > 0) opt.torque_limit = o.torque_limit;
  opt.max_iter = o.max_iter;
  if (const Result<void, OptimizeFailure> v = validate(opt); !v.ok()) throw bad_input(v.error);
  return opt;
}

ProgressCallback<problems::OptimizeProgress> optimize_progress(ProgressPrinter& bar, problems::Objective objective) {
  return bar.callback<problems::OptimizeProgress>([unit = std::string(unit_of(objective))](const problems::OptimizeProgress& p) {
    ProgressText t{p.iterations, 0, p.seconds, "iterations", {}};
    t.details.push_back(progress_number("objective %.4g ", p.objective) + unit);
    if (p.outer_total > 0) t.details.push_back("t_s point " + std::to_string(p.outer) + "/" + std::to_string(p.outer_total));
    t.details.push_back("solve " + std::to_string(p.solves));
    return t;
  });
}

int print_optimization(const problems::OptimizeSummary& s, bool failed, bool quiet) {
  if (failed) {
    std::cerr << "fivebar-plan: error: --optimize " << s.objective << ": " << s.solver << " status " << s.status << ": "
              << with_flags(s.message) << "\n"
              << (quiet ? "" : with_flags(s.full_report()));
    return kSolverFailed;
  }
  if (!quiet) std::cerr << "fivebar-plan: optimised (" << s.brief() << ")\n" << s.full_report();
  return kOk;
}

}  // namespace fivebar::cli
