#include "apps/optimize_cli.hpp"

#include <fivebar/report/optimization_yaml.hpp>


#include <charconv>
#include <cstdio>
#include <iostream>

#include "apps/cli_common.hpp"
#include <fivebar/problems/optimize.hpp>

namespace fivebar::cli {

void add_optimize_options(CLI::App& app, OptimizeCli& o) {
  app.add_option("--optimize", o.objective,
                 "optimise the free coefficients: torque (min ∫|tau|² dt), peak (min max |tau_i|), time (min t_f "
                 "under the torque limit)");
  app.add_option("--solver", o.solver, "ipopt or nlopt (SLSQP)")->capture_default_str();
  app.add_flag("--free-ts", o.free_ts, "also optimise the crossing time t_s (outer search over t_s / t_f)");
  app.add_option("--torque-limit", o.torque_limit, "torque limit per actuator (N·m; default: the robot's)");
  app.add_option("--max-iter", o.max_iter, "solver iterations")->capture_default_str();
  app.add_option("--ipopt-option", o.ipopt_options, "Ipopt option NAME=VALUE (repeatable)");
}

int run_optimize(const OptimizeCli& o, const Robot& robot, const PlanRequest& request, bool quiet, Plan& out,
                 std::string& yaml) {
  using namespace problems;
  OptimizeOptions opt;
  if (o.objective == "torque") opt.objective = Objective::torque;
  else if (o.objective == "peak") opt.objective = Objective::peak;
  else if (o.objective == "time") opt.objective = Objective::time;
  else throw BadInput{"--optimize", "'" + o.objective + "' is not one of torque, peak, time"};
  if (o.solver == "ipopt") opt.solver = Solver::ipopt;
  else if (o.solver == "nlopt") opt.solver = Solver::nlopt;
  else throw BadInput{"--solver", "'" + o.solver + "' is not one of ipopt, nlopt"};
  if (!o.ipopt_options.empty() && opt.solver != Solver::ipopt)
    throw BadInput{"--ipopt-option", "needs --solver ipopt"};
  for (const std::string& kv : o.ipopt_options) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
      throw BadInput{"--ipopt-option", "'" + kv + "' is not NAME=VALUE"};
    opt.ipopt_options.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
  }
  opt.degree = request.degree;
  opt.free_ts = o.free_ts;
  opt.singular_auto = o.singular_auto;
  opt.torque_limit = o.torque_limit;
  if (o.torque_limit != -1.0 && !(o.torque_limit > 0 && std::isfinite(o.torque_limit)))
    throw BadInput{"--torque-limit", std::to_string(o.torque_limit) + " N·m must be a positive finite torque"};
  opt.max_iter = o.max_iter;

  const OptimizeResult res = optimize(robot, request, opt);
  const OptimizeSummary& s = res.summary;
  if (res.outcome == OptimizeResult::Outcome::bad_input)
    return report("fivebar-plan", res.error.input, res.error.message, kBadInput);
  if (!res.ok()) {
    std::cerr << "fivebar-plan: error: --optimize " << s.objective << ": " << s.solver << " status " << s.status
              << ": " << s.message << "\n"
              << (quiet ? "" : s.full_report());
    return kSolverFailed;
  }
  out = res.plan;
  if (!quiet) std::cerr << "fivebar-plan: optimised (" << s.brief() << ")\n" << s.full_report();

  yaml = io::optimization_yaml(s, true);
  return kOk;
}

}  // namespace fivebar::cli
