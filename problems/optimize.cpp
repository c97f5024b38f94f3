#include "problems/optimize.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "problems/validation.hpp"

namespace fivebar::problems {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(const char* f, double a) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

const char* unit_of(Objective o) {
  switch (o) {
    case Objective::torque: return "N^2 m^2 s";
    case Objective::peak: return "N m";
    case Objective::time: return "s";
  }
  return "";
}

double measured(Objective o, const GridCheck& c, const CrossingPolynomial& p) {
  switch (o) {
    case Objective::torque: return c.integral_tau2;
    case Objective::peak: return c.peak_tau.maxCoeff();
    case Objective::time: return p.tf;
  }
  return kInf;
}

OptimizeResult bad(const std::string& input, const std::string& message) {
  OptimizeResult r;
  r.outcome = OptimizeResult::Outcome::bad_input;
  r.error = Error{Status::bad_input, input, message};
  return r;
}

// One optimisation at the request's t_s / t_f.
OptimizeResult solve_fixed(const Robot& robot, const PlanRequest& rq, const OptimizeOptions& opt, double limit) {
  OptimizeResult res;
  OptimizeSummary& sm = res.summary;
  const Result<Plan> p0 = plan(robot, rq);
  if (!p0.ok()) {
    res.outcome = OptimizeResult::Outcome::bad_input;
    res.error = p0.error;
    return res;
  }
  const Plan& start = p0.value;
  ProblemSettings st;
  st.objective = opt.objective;
  st.torque_limit = limit;
  st.min_sin2 = 1.0 / (robot.control.max_cond_b * robot.control.max_cond_b);
  st.grid_intervals = opt.grid_intervals;
  CrossingProblem prob(robot, start, st);
  sm.variables = prob.num_variables();
  sm.constraints = prob.num_rows();
  sm.free_coefficients = prob.num_free();
  sm.degree = start.poly.degree();
  Eigen::VectorXd x = prob.initial_point();
  const GridCheck c0 = check_on_grid(robot, start, prob.polynomial(x.data()), limit, opt.validation_rate);
  sm.objective_initial = measured(opt.objective, c0, prob.polynomial(x.data()));
  SolverOptions so;
  so.solver = opt.solver;
  so.max_iter = opt.max_iter;
  so.tol = opt.tol;
  so.ipopt_options = opt.ipopt_options;
  double grid_limit = limit;
  // Working set: with the torque and peak objectives most rows stay far from their bounds; with the
  // time objective every torque row tightens as t_f shrinks and re-solves with a grown set start
  // badly, so all rows are kept.
  if (opt.objective != Objective::time) prob.screen(x.data(), opt.objective == Objective::peak ? 0.6 : 0.3);
  int growths = 0, model_updates = 0;
  SolveReport last;
  for (int round = 0;;) {
    Eigen::VectorXd lo, up;
    prob.bounds(lo, up);
    x = x.cwiseMax(lo).cwiseMin(up);
    const SolveReport rep = solve(prob, x, so);
    last = rep;
    so.warm = &last;
    ++sm.solves;
    sm.iterations += rep.iterations;
    sm.evaluations += rep.evaluations;
    sm.status = rep.status;
    if (rep.bad_option) return bad("--ipopt-option", rep.message);
    x = rep.x;
    const CrossingPolynomial poly = prob.polynomial(x.data());
    if (!rep.converged) {
      int row = -1;
      prob.max_violation(x.data(), row);
      sm.most_violated = prob.describe(x.data(), row);
      sm.message = rep.message + "; most violated constraint: " + sm.most_violated;
      res.outcome = OptimizeResult::Outcome::failed;
      return res;
    }
    // Rows outside the working set that the optimum violates or nearly touches: add, re-solve.
    if (growths < 30 && prob.activate(x.data())) {
      ++growths;
      continue;
    }
    // Grid points whose model (full / reduced) differs at the optimum from the frozen one: re-solve.
    if (model_updates < 10 && prob.update_models(x.data())) {
      ++model_updates;
      continue;
    }
    const GridCheck chk = check_on_grid(robot, start, poly, limit, opt.validation_rate);
    sm.objective_final = measured(opt.objective, chk, poly);
    sm.peak_tau = chk.peak_tau.maxCoeff();
    sm.torque_violation = std::max(0.0, chk.torque_excess);
    sm.max_cond_b = chk.check.max_cond_b;
    sm.crossings = chk.check.crossings;
    sm.t_cross = poly.ts;
    sm.duration = poly.tf;
    sm.grid_torque_limit = grid_limit;
    if (chk.ok) {
      res.outcome = OptimizeResult::Outcome::ok;
      res.plan = start;
      res.plan.poly = poly;
      res.plan.request.t_cross = poly.ts;
      res.plan.request.duration = poly.tf;
      res.plan.request.degree = poly.degree();
      res.plan.check = chk.check;
      sm.converged = true;
      sm.message = round == 0 ? "optimum meets every limit on the validation grid"
                              : "optimum meets every limit on the validation grid after " + std::to_string(round) +
                                    " tightening(s) of the optimisation grid";
      return res;
    }
    // The coarse grid met the limits but the validation grid does not: tighten and re-solve.
    const bool torque_only = chk.torque_excess > 0 && chk.min_sin2 >= st.min_sin2 && chk.check.crossings == 1 &&
                             chk.message.find("feedforward torque") != std::string::npos;
    const bool clearance = chk.min_sin2 < st.min_sin2;
    if (round >= opt.max_tighten || !(torque_only || clearance)) {
      sm.most_violated = "validation grid: " + chk.message;
      sm.message = "the optimum breaks a limit on the " + fmt("%.0f Hz validation grid", opt.validation_rate) +
                   (round >= opt.max_tighten ? " after " + std::to_string(round) + " tightening(s)" : std::string()) +
                   ": " + chk.message;
      res.outcome = OptimizeResult::Outcome::failed;
      return res;
    }
    if (torque_only) {
      grid_limit -= chk.torque_excess + 1e-3 * limit;
      if (!(grid_limit > 0)) {
        sm.most_violated = "validation grid: " + chk.message;
        sm.message = "cannot tighten the torque limit further: " + chk.message;
        res.outcome = OptimizeResult::Outcome::failed;
        return res;
      }
      prob.set_torque_limit(grid_limit);
    }
    if (clearance) prob.set_min_sin2(prob.settings().min_sin2 * 1.05);
    ++round;
  }
}

}  // namespace

std::string OptimizeSummary::brief() const {
  return solver + ", " + objective + ": " + status + ", " + std::to_string(iterations) + " iterations, " +
         fmt("%.2f ms, ", time_s * 1e3) + fmt("objective %.6g -> ", objective_initial) +
         fmt("%.6g ", objective_final) + objective_unit;
}

std::string OptimizeSummary::full_report() const {
  std::string s;
  auto line = [&](const std::string& k, const std::string& v) {
    s += "  " + k + std::string(k.size() < 21 ? 21 - k.size() : 1, ' ') + v + "\n";
  };
  line("solver", solver + " (" + status + ")");
  line("objective", objective + " [" + objective_unit + "]");
  line("initial", fmt("%.8g", objective_initial) + fmt(" (closed form at degree %.0f)", degree));
  line("closed form", fmt("%.8g", objective_closed_form) + fmt(" (planner default, degree %.0f)", closed_form_degree));
  line("final", fmt("%.8g", objective_final) + " (validation grid)");
  line("iterations", std::to_string(iterations) + " in " + std::to_string(solves) + " solve(s), " +
                         std::to_string(evaluations) + " objective evaluations");
  line("time", fmt("%.2f ms", time_s * 1e3));
  line("problem", std::to_string(variables) + " variables (" + std::to_string(free_coefficients) +
                      " free coefficients), " + std::to_string(constraints) + " constraints on " +
                      std::to_string(grid_intervals) + " grid intervals, degree " + std::to_string(degree));
  line("t_s, t_f", fmt("%.6g s, ", t_cross) + fmt("%.6g s", duration));
  line("torque limit", fmt("%.6g N·m", torque_limit) + fmt(" (grid limit %.6g N·m)", grid_torque_limit));
  line("peak |tau|", fmt("%.6g N·m", peak_tau) + fmt(", violation %.3g N·m", torque_violation));
  line("max cond(B)", fmt("%.4g", max_cond_b) + ", Type 2 crossings " + std::to_string(crossings));
  line("outcome", message);
  return s;
}

OptimizeResult optimize(const Robot& robot, const PlanRequest& request, const OptimizeOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const double limit = opt.torque_limit < 0 ? robot.control.torque_limit : opt.torque_limit;
  if (!std::isfinite(limit) || !(limit > 0))
    return bad("--torque-limit", fmt("%g N·m must be a positive finite torque", limit));
  if (opt.max_iter < 1 || opt.max_iter > 100000)
    return bad("--max-iter", std::to_string(opt.max_iter) + " must be in 1..100000");
  if (opt.grid_intervals < 10 || opt.grid_intervals > 5000)
    return bad("grid_intervals", std::to_string(opt.grid_intervals) + " must be in 10..5000");
  if (!(opt.tol > 0) || !(opt.tol < 1)) return bad("tol", fmt("%g must be in (0, 1)", opt.tol));
  CrossingConditions cc;
  cc.vanish = request.vanish;
  cc.rest_acceleration = request.rest_acceleration;
  cc.criterion = request.criterion;
  const int dmin = default_degree(cc);
  PlanRequest rq = request;
  rq.degree = opt.degree == 0 ? std::min(dmin + 2, kMaxDegree) : opt.degree;
  if (rq.degree < dmin || rq.degree > kMaxDegree)
    return bad("--degree", std::to_string(rq.degree) + " must be in " + std::to_string(dmin) + ".." +
                               std::to_string(kMaxDegree) + " to leave free coefficients to optimise");

  OptimizeResult best;
  if (!opt.free_ts) {
    best = solve_fixed(robot, rq, opt, limit);
  } else {
    // Outer search over σ = t_s / t_f: a scan, then golden section around the best (each point one
    // inner solve; failed inner solves count as +inf).
    const double tf = rq.duration;
    int solves = 0, iters = 0, evals = 0;
    auto at = [&](double sigma, OptimizeResult& out) {
      PlanRequest r = rq;
      r.t_cross = sigma * tf;
      out = solve_fixed(robot, r, opt, limit);
      solves += out.summary.solves;
      iters += out.summary.iterations;
      evals += out.summary.evaluations;
      return out.ok() ? out.summary.objective_final : kInf;
    };
    OptimizeResult first;
    double fbest = at(rq.t_cross / tf, first);
    double sbest = rq.t_cross / tf;
    best = first;
    for (int i = 0; i <= 8; ++i) {
      const double sg = 0.3 + 0.05 * i;
      OptimizeResult r;
      const double f = at(sg, r);
      if (f < fbest) fbest = f, sbest = sg, best = r;
    }
    if (std::isfinite(fbest)) {
      const double g = 0.6180339887498949;
      double lo = std::max(0.02, sbest - 0.05), hi = std::min(0.98, sbest + 0.05);
      double s1 = hi - g * (hi - lo), s2 = lo + g * (hi - lo);
      OptimizeResult r1, r2;
      double f1 = at(s1, r1), f2 = at(s2, r2);
      for (int it = 0; it < 8; ++it) {
        if (f1 < fbest) fbest = f1, best = r1;
        if (f2 < fbest) fbest = f2, best = r2;
        if (f1 <= f2) {
          hi = s2, s2 = s1, f2 = f1, r2 = r1;
          s1 = hi - g * (hi - lo);
          f1 = at(s1, r1);
        } else {
          lo = s1, s1 = s2, f1 = f2, r1 = r2;
          s2 = lo + g * (hi - lo);
          f2 = at(s2, r2);
        }
      }
      if (f1 < fbest) fbest = f1, best = r1;
      if (f2 < fbest) fbest = f2, best = r2;
    }
    best.summary.solves = solves;
    best.summary.iterations = iters;
    best.summary.evaluations = evals;
    if (!best.ok() && best.outcome != OptimizeResult::Outcome::bad_input && best.summary.message.empty())
      best.summary.message = "no t_s in the search range gave a feasible optimum";
  }
  OptimizeSummary& sm = best.summary;
  const double fs = std::max(robot.dynamics.fs1, robot.dynamics.fs2);
  if (best.outcome == OptimizeResult::Outcome::failed && limit < fs)
    sm.message += fmt("; the torque limit %g N·m is below the Coulomb friction ", limit) +
                  fmt("max(fs1, fs2) = %g N·m, which any motion at speed must overcome", fs);
  sm.solver = opt.solver == Solver::ipopt ? "ipopt" : "nlopt (SLSQP)";
  sm.objective = objective_name(opt.objective);
  sm.objective_unit = unit_of(opt.objective);
  sm.torque_limit = limit;
  sm.grid_intervals = opt.grid_intervals;
  sm.degree = rq.degree;
  sm.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The planner's default closed form at the same t_s, t_f, for comparison.
  PlanRequest rc = request;
  rc.degree = 0;
  const Result<Plan> pc = plan(robot, rc);
  if (pc.ok()) {
    const GridCheck cc0 = check_on_grid(robot, pc.value, pc.value.poly, limit, opt.validation_rate);
    sm.objective_closed_form = measured(opt.objective, cc0, pc.value.poly);
    sm.closed_form_degree = pc.value.request.degree;
  } else {
    sm.objective_closed_form = kInf;
  }
  sm.options = {{"objective", sm.objective},
                {"solver", opt.solver == Solver::ipopt ? "ipopt" : "nlopt"},
                {"degree", std::to_string(rq.degree)},
                {"free_ts", opt.free_ts ? "true" : "false"},
                {"torque_limit", fmt("%.17g", limit)},
                {"max_iter", std::to_string(opt.max_iter)},
                {"tol", fmt("%.17g", opt.tol)},
                {"grid_intervals", std::to_string(opt.grid_intervals)},
                {"max_tighten", std::to_string(opt.max_tighten)},
                {"validation_rate", fmt("%.17g", opt.validation_rate)}};
  if (opt.solver == Solver::ipopt) {
    sm.options.push_back({"ipopt.hessian_approximation", "limited-memory"});
    for (const auto& [k, v] : opt.ipopt_options) sm.options.push_back({"ipopt." + k, v});
  } else {
    sm.options.push_back({"nlopt.algorithm", "LD_SLSQP"});
  }
  return best;
}

}  // namespace fivebar::problems
