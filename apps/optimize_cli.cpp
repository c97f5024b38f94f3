#include "apps/optimize_cli.hpp"

#include <iostream>

#include "apps/cli_common.hpp"

namespace fivebar::cli {

void add_optimize_options(CLI::App& app, OptimizeCli& o) {
  app.add_option("--optimize", o.objective,
                 "optimise the free coefficients: torque (min ∫|tau|² dt), peak (min max |tau_i|), time (min t_f "
                 "under the torque limit), or robustness (the probability of crossing on the plants the identification "
                 "allows: docs/optimisation.md \"Robust crossings\")");
  app.add_option("--solver", o.solver, "ipopt or nlopt (SLSQP)")->capture_default_str();
  app.add_flag("--free-ts", o.free_ts, "also optimise the crossing time t_s (outer search over t_s / t_f)");
  o.torque_limit_option =
      app.add_option("--torque-limit", o.torque_limit, "torque limit per actuator (N·m; default: the robot's)");
  app.add_option("--max-iter", o.max_iter, "solver iterations")->capture_default_str();
  app.add_option("--ipopt-option", o.ipopt_options, "Ipopt option NAME=VALUE (repeatable)");
  app.add_option("--errors", o.errors, "with --optimize robustness: sampled (the robot file's uncertainty) or box:m3=0.10,zz=0.05,... (relative errors: the corners and uniform inside)")
      ->capture_default_str();
  app.add_option("--plant-profile", o.plant_profile, "with --optimize robustness: ideal or realistic (docs/simulation.md \"Plant profiles\")")
      ->capture_default_str();
  app.add_option("--budget", o.budget, "with --optimize robustness: wall time of the whole design, certification included (s)")->capture_default_str();
  app.add_option("--certify-trials", o.certify_trials, "with --optimize robustness: fresh plants of the certification (>= 1000)")
      ->capture_default_str();
  app.add_option("--max-evaluations", o.max_evaluations, "with --optimize robustness: candidates replayed at most")->capture_default_str();
  app.add_option("--ts-bounds", o.ts_bounds, "with --optimize robustness: bounds LO,HI of t_s / t_f (default 0.15,0.85)");
  app.add_option("--duration-bounds", o.duration_bounds, "with --optimize robustness: also search t_f within LO,HI (s)");
  app.add_option("--cond-threshold-bounds", o.cond_bounds,
                 "with --optimize robustness: bounds LO,HI of the multi-model law's cond(A) threshold (default: the robot's / 3 .. x 3)");
}

pipeline::RobustOptions robust_options(const CLI::App& app, const OptimizeCli& o, const PlanRequest& request, long trials,
                                       const std::string& seed, int jobs) {
  pipeline::RobustOptions r;
  const Result<PlantSpec, SimError> spec = parse_plant_spec(o.errors);
  if (!spec.ok()) throw BadInput{"--errors", spec.error.message};
  if (spec.value.kind != PlantSpec::Kind::sampled && spec.value.kind != PlantSpec::Kind::box)
    throw BadInput{"--errors", "'" + o.errors + "' is not sampled or box:NAME=E,..."};
  if (spec.value.profile == PlantProfile::realistic)
    throw BadInput{"--errors", "'" + o.errors + "': give the profile with --plant-profile realistic"};
  r.plants = spec.value;
  if (const std::optional<PlantProfile> p = parse_plant_profile(o.plant_profile)) r.profile = *p;
  else throw BadInput{"--plant-profile", "'" + o.plant_profile + "' is not one of ideal, realistic"};
  r.budget = o.budget;
  r.certify_trials = o.certify_trials;
  r.max_evaluations = o.max_evaluations;
  if (app.count("--trials")) r.trials = trials;
  r.seed = parse_seed(seed);
  r.jobs = jobs_or_cores(app, jobs);
  r.degree = request.degree;
  r.singular_auto = o.singular_auto;
  if (!o.ts_bounds.empty()) {
    const Vec2 b = parse_pair("--ts-bounds", o.ts_bounds);
    r.sigma_min = b.x(), r.sigma_max = b.y();
  }
  if (!o.duration_bounds.empty()) {
    const Vec2 b = parse_pair("--duration-bounds", o.duration_bounds);
    r.duration_min = b.x(), r.duration_max = b.y();
    if (!(b.x() > 0 && b.x() < b.y() && b.y() <= 3600))
      throw BadInput{"--duration-bounds", o.duration_bounds + " s must satisfy 0 < LO < HI <= 3600"};
    if (!(request.duration >= b.x() && request.duration <= b.y()))
      throw BadInput{"--duration-bounds", o.duration_bounds + " s must hold --duration " + number(request.duration) + " s (the closed form's)"};
  }
  if (!o.cond_bounds.empty()) {
    const Vec2 b = parse_pair("--cond-threshold-bounds", o.cond_bounds);
    r.cond_min = b.x(), r.cond_max = b.y();
  }
  if (const Result<void, pipeline::Failure> v = validate(r); !v.ok()) throw bad_input(v.error);
  return r;
}

ProgressCallback<pipeline::RobustProgress> robust_progress(ProgressPrinter& bar) {
  return bar.callback<pipeline::RobustProgress>([](const pipeline::RobustProgress& p) {
    ProgressText t{p.evaluations, 0, p.seconds, "candidates", {}};
    t.details.push_back(progress_number("best score %.4f", p.best));
    t.details.push_back(progress_number("closed form %.4f", p.closed_form));
    t.details.push_back(p.stage == 1 ? "scan" : "BOBYQA");
    return t;
  });
}

problems::OptimizeOptions optimize_options(const OptimizeCli& o, const PlanRequest& request) {
  using namespace problems;
  OptimizeOptions opt;
  if (const std::optional<Objective> ob = parse_objective(o.objective)) opt.objective = *ob;
  else throw BadInput{"--optimize", "'" + o.objective + "' is not one of torque, peak, time, robustness"};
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
