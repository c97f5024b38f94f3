#include <fivebar/problems/optimize.hpp>
#include <fivebar/problems/design.hpp>

#include <fivebar/planner/format.hpp>
#include "problems/crossing_problem.hpp"
#include "problems/solvers.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <fivebar/model/singularity.hpp>

namespace fivebar::problems {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Outcome = Result<Optimized, OptimizeFailure>;

double measured(Objective o, const PathCheck& c, const CrossingPolynomial& p) {
  switch (o) {
    case Objective::torque: return c.integral_tau2;
    case Objective::peak: return c.peak_tau.maxCoeff();
    case Objective::time: return p.tf;
  }
  return kInf;
}

Outcome bad(const std::string& field, const std::string& message) {
  return Outcome::failure(OptimizeFailure::bad_input, field, message);
}

// A failure that keeps the summary of what the solver did.
Outcome failed(Optimized v) {
  Outcome r = Outcome::failure(OptimizeFailure::solver_failed, "", v.summary.message);
  r.value = std::move(v);
  return r;
}

// The path checker of the planner with torque accounting: the optimiser's only validation.
Result<PathCheck, PlanFailure> check_on_grid(const Robot& robot, const Trajectory& traj, double limit, double rate) {
  PathCheckOptions o;
  o.grid_rate = rate;
  o.torques = true;
  o.torque_limit = limit;
  return check_path(robot, traj, o);
}
// The robot without its motion limits: the planner's closed form is the optimiser's start even
// where it breaks one (the solver then starts infeasible), and its comparison figures.
Robot without_limits(const Robot& robot) {
  Robot r = robot;
  r.limits = Limits{};
  return r;
}

// Tightens the grid motion limits that the validation grid `chk` saw broken, like the torque
// limit: by the excess over the user's limit plus 1e-3 of it. The reported (worst) violation by
// its limit_excess, every other by its measured peak. False, with `why`, when a limit cannot be
// tightened further (it would reach 0, or a range would close).
bool tighten_limits(const Limits& user, const PathCheck& chk, Limits& grid, bool& tightened, std::string& why) {
  tightened = false;
  auto cut = [&](double& g, double u, double excess, const char* what, int j) {
    if (!(excess > 0)) return true;
    g -= excess + 1e-3 * u;
    tightened = true;
    if (g > 0) return true;
    why = std::string("cannot tighten the ") + what + (j >= 0 ? " of joint " + std::to_string(j + 1) : std::string()) +
          " further";
    return false;
  };
  const PathViolation v = chk.violation;
  for (int j = 0; j < 2; ++j) {
    const bool worst = chk.limit_joint == j;
    double ev = chk.peak_qd[j] - user.joint_velocity[j], ea = chk.peak_qdd[j] - user.joint_acceleration[j];
    if (worst && v == PathViolation::joint_velocity) ev = std::max(ev, chk.limit_excess);
    if (worst && v == PathViolation::joint_acceleration) ea = std::max(ea, chk.limit_excess);
    if (std::isfinite(user.joint_velocity[j]) && !cut(grid.joint_velocity[j], user.joint_velocity[j], ev, "velocity limit", j))
      return false;
    if (std::isfinite(user.joint_acceleration[j]) &&
        !cut(grid.joint_acceleration[j], user.joint_acceleration[j], ea, "acceleration limit", j))
      return false;
    if (user.has_range(j)) {
      double er = -chk.min_range_margin[j];
      if (worst && v == PathViolation::joint_range) er = std::max(er, chk.limit_excess);
      double half = 0.5 * (grid.joint_max[j] - grid.joint_min[j]);
      if (!cut(half, 0.5 * (user.joint_max[j] - user.joint_min[j]), er, "range", j)) return false;
      const double mid = 0.5 * (grid.joint_max[j] + grid.joint_min[j]);  // narrowed about its middle
      grid.joint_min[j] = mid - half, grid.joint_max[j] = mid + half;
    }
  }
  if (std::isfinite(user.task_speed)) {
    double es = chk.peak_speed - user.task_speed;
    if (v == PathViolation::task_speed) es = std::max(es, chk.limit_excess);
    if (!cut(grid.task_speed, user.task_speed, es, "task speed limit", -1)) return false;
  }
  return true;
}

bool is_limit(PathViolation v) {
  return v == PathViolation::joint_velocity || v == PathViolation::joint_acceleration ||
         v == PathViolation::joint_range || v == PathViolation::task_speed;
}

// The start's trajectory with another polynomial (whose t_s is the crossing time: `time` scales it).
Trajectory with_poly(const Trajectory& t, const CrossingPolynomial& p) {
  Trajectory out = t;
  out.poly = p;
  out.crossing.time = p.ts;
  return out;
}

// One optimisation at the request's t_s / t_f.
// --singular auto: the locus fields of `loc` from locus_range (problems/design.hpp).
bool initial_locus_point(const Robot& robot, const PlanRequest& rq, ProblemSettings& loc, Vec2& point,
                         std::string& why) {
  LocusRange r;
  if (!locus_range(robot, rq, r, why)) return false;
  loc.locus_variable = true;
  loc.branch = r.branch;
  loc.q1 = r.q1, loc.q1_min = r.q1_min, loc.q1_max = r.q1_max;
  point = r.point;
  return true;
}

// The progress of one optimize() call, fed by the solver's per-iteration hook (SolverOptions::on_iteration).
struct Tracker {
  const ProgressCallback<OptimizeProgress>& cb;
  ProgressClock clock;
  OptimizeProgress now;
  int base = 0;  // iterations of the finished solves
  static void hook(void* self, int iteration, double objective) {
    Tracker& t = *static_cast<Tracker*>(self);
    t.now.iterations = t.base + iteration;
    t.now.objective = objective;
    if (t.clock.due(t.cb.period, t.now.seconds)) t.cb.call(t.now);
  }
};

Outcome solve_fixed(const Robot& robot, const PlanRequest& rq, const PlanOptions& po, const OptimizeOptions& opt,
                    double limit, const ProblemSettings& loc, Tracker* track = nullptr) {
  Optimized res;
  OptimizeSummary& sm = res.summary;
  const Result<Plan, PlanFailure> p0 = plan(without_limits(robot), rq, po);
  if (!p0.ok()) return Outcome::failure(rekind(p0.error, OptimizeFailure::bad_input));
  const Plan& start = p0.value;
  ProblemSettings st;
  st.objective = opt.objective;
  st.torque_limit = limit;
  st.min_sin2 = 1.0 / (robot.control.max_cond_b * robot.control.max_cond_b);
  st.grid_intervals = opt.grid_intervals;
  st.locus_variable = loc.locus_variable;
  st.branch = loc.branch;
  st.q1 = loc.q1, st.q1_min = loc.q1_min, st.q1_max = loc.q1_max;
  st.limits = robot.limits;
  CrossingProblem prob(robot, start, st);
  sm.variables = prob.num_variables();
  sm.constraints = prob.num_rows();
  sm.free_coefficients = prob.num_free();
  sm.degree = start.trajectory.poly.degree();
  Eigen::VectorXd x = prob.initial_point();
  const CrossingPolynomial poly0 = prob.polynomial(x.data());
  const PathCheck c0 = check_on_grid(robot, with_poly(start.trajectory, poly0), limit, opt.validation_rate).value;
  sm.objective_initial = measured(opt.objective, c0, poly0);
  SolverOptions so;
  so.solver = opt.solver;
  so.max_iter = opt.max_iter;
  so.tol = opt.tol;
  so.ipopt_options = opt.ipopt_options;
  if (track != nullptr) so.on_iteration = &Tracker::hook, so.on_iteration_context = track;
  double grid_limit = limit;
  Limits grid_limits = robot.limits;
  sm.grid_limits = grid_limits;
  // Working set: with the torque and peak objectives most rows stay far from their bounds; with the
  // time objective every torque row tightens as t_f shrinks and re-solves with a grown set start
  // badly, so all rows are kept. So they are when the start breaks a motion limit (one below the
  // closed form's peak): the path must then change shape, and rows far from their bounds at the
  // start become active on the way; screened, Ipopt stopped at local infeasibility on the bundled
  // example with |q̈| ≤ 75 % of the closed form's peak (docs/limits.md); with all rows it converges.
  if (opt.objective != Objective::time && !prob.breaks_motion_limit(x.data()))
    prob.screen(x.data(), opt.objective == Objective::peak ? 0.6 : 0.3);
  int growths = 0, model_updates = 0;
  SolveReport last;
  for (int round = 0;;) {
    Eigen::VectorXd lo, up;
    prob.bounds(lo, up);
    x = x.cwiseMax(lo).cwiseMin(up);
    if (track != nullptr) ++track->now.solves;
    const SolveReport rep = solve(prob, x, so);
    if (track != nullptr) track->base += rep.iterations;
    last = rep;
    so.warm = &last;
    ++sm.solves;
    sm.iterations += rep.iterations;
    sm.evaluations += rep.evaluations;
    sm.status = rep.status;
    if (rep.bad_option) return bad("OptimizeOptions::ipopt_options", rep.message);
    if (rep.unavailable) {
      sm.message = rep.message;
      return failed(std::move(res));
    }
    x = rep.x;
    const CrossingPolynomial poly = prob.polynomial(x.data());
    if (!rep.converged) {
      int row = -1;
      prob.max_violation(x.data(), row);
      sm.most_violated = prob.describe(x.data(), row);
      sm.message = rep.message + "; most violated constraint: " + sm.most_violated;
      return failed(std::move(res));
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
    const Result<PathCheck, PlanFailure> checked = check_on_grid(robot, with_poly(start.trajectory, poly), limit,
                                                                 opt.validation_rate);
    if (checked.error.kind == PlanFailure::bad_input) return Outcome::failure(rekind(checked.error, OptimizeFailure::bad_input));
    const PathCheck& chk = checked.value;
    sm.measured = true;
    sm.objective_final = measured(opt.objective, chk, poly);
    sm.peak_tau = chk.peak_tau.maxCoeff();
    sm.torque_violation = std::max(0.0, chk.torque_excess);
    sm.max_cond_b = chk.max_cond_b;
    sm.crossings = chk.crossings;
    sm.t_cross = poly.ts;
    sm.duration = poly.tf;
    sm.grid_torque_limit = grid_limit;
    sm.grid_limits = grid_limits;
    sm.limits_checked = chk.limits_checked;
    sm.peak_qd = chk.peak_qd, sm.peak_qdd = chk.peak_qdd;
    sm.min_range_margin = chk.min_range_margin;
    sm.peak_speed = chk.peak_speed;
    if (checked.ok()) {
      res.plan = start;
      res.plan.trajectory.poly = poly;
      res.plan.trajectory.crossing.time = poly.ts;
      res.plan.request.t_cross = poly.ts;
      res.plan.request.duration = poly.tf;
      res.plan.request.degree = poly.degree();
      res.plan.check = chk;
      if (st.locus_variable) {
        res.plan.request.singular = prob.singular_point(x.data());
        Pose lp;
        if (locus_pose(robot.geometry, robot.working_mode, st.branch, x[prob.num_free()], lp))
          res.plan.trajectory.crossing.null_direction = null_direction(matrix_a(lp));
      }
      sm.converged = true;
      sm.message = round == 0 ? "optimum meets every limit on the validation grid"
                              : "optimum meets every limit on the validation grid after " + std::to_string(round) +
                                    " tightening(s) of the optimisation grid";
      return Outcome::success(std::move(res));
    }
    // The coarse grid met the limits but the validation grid does not: tighten and re-solve. Only a
    // torque, motion-limit or Type 1 violation can be tightened away; a graze or a wrong crossing cannot.
    const std::string& why = checked.error.message;
    const bool motion = is_limit(chk.violation);
    const bool torque_only = chk.violation == PathViolation::torque || (motion && chk.torque_excess > 0);
    const bool clearance = chk.violation == PathViolation::type1;
    if (round >= opt.max_tighten || !(torque_only || clearance || motion)) {
      sm.most_violated = "validation grid: " + why;
      sm.message = "the optimum breaks a limit on the " + fmt("%.0f Hz validation grid", opt.validation_rate) +
                   (round >= opt.max_tighten ? " after " + std::to_string(round) + " tightening(s)" : std::string()) +
                   ": " + why;
      return failed(std::move(res));
    }
    if (torque_only) {
      grid_limit -= chk.torque_excess + 1e-3 * limit;
      if (!(grid_limit > 0)) {
        sm.most_violated = "validation grid: " + why;
        sm.message = "cannot tighten the torque limit further: " + why;
        return failed(std::move(res));
      }
      prob.set_torque_limit(grid_limit);
    }
    if (clearance) prob.set_min_sin2(prob.settings().min_sin2 * 1.05);
    if (motion) {
      bool tightened = false;
      std::string cannot;
      if (!tighten_limits(robot.limits, chk, grid_limits, tightened, cannot) || !tightened) {
        sm.most_violated = "validation grid: " + why;
        sm.message = (cannot.empty() ? std::string("no motion limit to tighten") : cannot) + ": " + why;
        return failed(std::move(res));
      }
      prob.set_limits(grid_limits);
      sm.grid_limits = grid_limits;
    }
    ++round;
  }
}

}  // namespace

std::string OptimizeSummary::brief() const {
  return solver + ", " + objective + ": " + status + ", " + std::to_string(iterations) + " iterations, " +
         fmt("%.2f ms, ", time_s * 1e3) + fmt("objective %.6g -> ", objective_initial) +
         (measured ? fmt("%.6g ", objective_final) : std::string("(no optimum) ")) + objective_unit;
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
  const std::string none = "not measured (the solver gave no optimum to check)";
  line("final", measured ? fmt("%.8g", objective_final) + " (validation grid)" : none);
  line("iterations", std::to_string(iterations) + " in " + std::to_string(solves) + " solve(s), " +
                         std::to_string(evaluations) + " objective evaluations");
  line("time", fmt("%.2f ms", time_s * 1e3));
  line("problem", std::to_string(variables) + " variables (" + std::to_string(free_coefficients) +
                      " free coefficients), " + std::to_string(constraints) + " constraints on " +
                      std::to_string(grid_intervals) + " grid intervals, degree " + std::to_string(degree));
  line("t_s, t_f", measured ? fmt("%.6g s, ", t_cross) + fmt("%.6g s", duration) : none);
  line("torque limit", fmt("%.6g N·m", torque_limit) + (measured ? fmt(" (grid limit %.6g N·m)", grid_torque_limit) : ""));
  line("peak |tau|", measured ? fmt("%.6g N·m", peak_tau) + fmt(", violation %.3g N·m", torque_violation) : none);
  line("max cond(B)", measured ? fmt("%.4g", max_cond_b) + ", Type 2 crossings " + std::to_string(crossings) : none);
  // Motion limits (docs/limits.md): each finite one, its grid value, and the validation grid's peak.
  const bool peaks = measured && limits_checked;
  for (int j = 0; j < 2; ++j) {
    const std::string jn = std::to_string(j + 1);
    if (std::isfinite(limits.joint_velocity[j]))
      line("qd" + jn + " limit", fmt("%.6g rad/s", limits.joint_velocity[j]) +
                                     fmt(" (grid %.6g)", grid_limits.joint_velocity[j]) +
                                     (peaks ? fmt(", peak %.6g rad/s", peak_qd[j]) : std::string()));
    if (std::isfinite(limits.joint_acceleration[j]))
      line("qdd" + jn + " limit", fmt("%.6g rad/s²", limits.joint_acceleration[j]) +
                                     fmt(" (grid %.6g)", grid_limits.joint_acceleration[j]) +
                                     (peaks ? fmt(", peak %.6g rad/s²", peak_qdd[j]) : std::string()));
    if (limits.has_range(j))
      line("q" + jn + " range", fmt("[%.6g, ", limits.joint_min[j]) + fmt("%.6g] rad", limits.joint_max[j]) +
                                    fmt(" (grid [%.6g, ", grid_limits.joint_min[j]) + fmt("%.6g])", grid_limits.joint_max[j]) +
                                    (peaks ? fmt(", margin %.6g rad", min_range_margin[j]) : std::string()));
  }
  if (std::isfinite(limits.task_speed))
    line("speed limit", fmt("%.6g m/s", limits.task_speed) + fmt(" (grid %.6g)", grid_limits.task_speed) +
                          (peaks ? fmt(", peak %.6g m/s", peak_speed) : std::string()));
  line("outcome", message);
  return s;
}

const char* to_string(Objective o) {
  switch (o) {
    case Objective::torque: return "torque";
    case Objective::peak: return "peak";
    case Objective::time: return "time";
  }
  return "?";
}
std::optional<Objective> parse_objective(std::string_view s) {
  for (Objective o : {Objective::torque, Objective::peak, Objective::time})
    if (s == to_string(o)) return o;
  return std::nullopt;
}
const char* unit_of(Objective o) {
  switch (o) {
    case Objective::torque: return "N^2 m^2 s";
    case Objective::peak: return "N m";
    case Objective::time: return "s";
  }
  return "";
}
const char* to_string(Solver s) { return s == Solver::ipopt ? "ipopt" : "nlopt"; }
std::optional<Solver> parse_solver(std::string_view s) {
  if (s == "ipopt") return Solver::ipopt;
  if (s == "nlopt") return Solver::nlopt;
  return std::nullopt;
}

Result<void, OptimizeFailure> validate(const OptimizeOptions& opt) {
  using R = Result<void, OptimizeFailure>;
  if (opt.torque_limit && !(std::isfinite(*opt.torque_limit) && *opt.torque_limit > 0))
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::torque_limit",
                      fmt("%g N·m must be a positive finite torque", *opt.torque_limit));
  if (opt.degree != 0 && (opt.degree < 1 || opt.degree > kMaxDegree))
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::degree",
                      std::to_string(opt.degree) + " must be 0 (the default) or at most " + std::to_string(kMaxDegree));
  if (opt.max_iter < 1 || opt.max_iter > 100000)
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::max_iter",
                      std::to_string(opt.max_iter) + " must be in 1..100000");
  if (opt.grid_intervals < 10 || opt.grid_intervals > 5000)
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::grid_intervals",
                      std::to_string(opt.grid_intervals) + " must be in 10..5000");
  if (!(opt.tol > 0) || !(opt.tol < 1))
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::tol", fmt("%g must be in (0, 1)", opt.tol));
  if (opt.max_tighten < 0 || opt.max_tighten > 100)
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::max_tighten",
                      std::to_string(opt.max_tighten) + " must be in 0..100");
  if (!valid_grid_rate(opt.validation_rate))
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::validation_rate",
                      fmt("%g Hz", opt.validation_rate) + " must be in [10 kHz, 10 MHz]");
  if (!opt.ipopt_options.empty() && opt.solver != Solver::ipopt)
    return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::ipopt_options", "needs OptimizeOptions::solver ipopt");
  for (size_t i = 0; i < opt.ipopt_options.size(); ++i) {
    const auto& [k, v] = opt.ipopt_options[i];
    auto refuse = [&](const std::string& why) {
      return R::failure(OptimizeFailure::bad_input, "OptimizeOptions::ipopt_options", "'" + k + "=" + v + "' " + why);
    };
    if (k.empty() || v.empty()) return refuse("is not NAME=VALUE");
    for (size_t j = 0; j < i; ++j)
      if (opt.ipopt_options[j].first == k) return refuse("sets " + k + " a second time");
    // Ipopt writing files or the console would bypass the tools' outputs (README "Bad input").
    if (k == "output_file" || k == "option_file_name" || k == "sb" || k.rfind("print_", 0) == 0 || k.rfind("file_", 0) == 0)
      return refuse("is refused: Ipopt's own output would bypass the tools' files and standard output "
                    "(the optimisation block of a YAML trajectory records the solve)");
    if (k == "max_iter") return refuse("is refused: set it with OptimizeOptions::max_iter");
    double x = 0;  // a number is decimal and finite, as everywhere else
    const auto r = std::from_chars(v.data(), v.data() + v.size(), x, std::chars_format::general);
    if (r.ec == std::errc() && r.ptr == v.data() + v.size() && !std::isfinite(x)) return refuse("is not a finite number");
  }
  return R::success();
}

Result<Optimized, OptimizeFailure> optimize(const Robot& robot, const PlanRequest& request, const OptimizeOptions& opt,
                                            const PlanOptions& plan_options) {
  const auto t0 = std::chrono::steady_clock::now();
  Tracker tracker{opt.progress, {}, {}, 0};
  Tracker* const track = opt.progress ? &tracker : nullptr;
  if (Result<void, OptimizeFailure> v = validate(opt); !v.ok()) return Outcome::failure(v.error);
  const double limit = opt.torque_limit.value_or(robot.control.torque_limit);
  if (!std::isfinite(limit) || !(limit > 0))
    return bad("OptimizeOptions::torque_limit", fmt("%g N·m must be a positive finite torque", limit));
  if (Result<void, PlanFailure> v = validate(request, plan_options); !v.ok())
    return Outcome::failure(rekind(v.error, OptimizeFailure::bad_input));
  if (!valid_grid_size(opt.validation_rate, request.duration))
    return bad("OptimizeOptions::validation_rate",
               fmt("%g Hz", opt.validation_rate) + fmt(" over %g s is more than 1e9 grid points", request.duration));
  CrossingConditions cc;
  cc.vanish = request.vanish;
  cc.rest_acceleration = request.rest_acceleration;
  cc.criterion = request.criterion;
  const int dmin = default_degree(cc);
  PlanRequest rq = request;
  PlanOptions po = plan_options;
  rq.degree = opt.degree == 0 ? std::min(dmin + 2, kMaxDegree) : opt.degree;
  if (rq.degree < dmin || rq.degree > kMaxDegree)
    return bad("OptimizeOptions::degree", std::to_string(rq.degree) + " must be in " + std::to_string(dmin) + ".." +
                                              std::to_string(kMaxDegree) + " to leave free coefficients to optimise");

  ProblemSettings loc;  // locus fields only
  if (opt.singular_auto) {
    if (request.criterion != Criterion::wp_zero)
      return bad("OptimizeOptions::singular_auto",
                 "'auto' needs PlanRequest::criterion wp-zero (the reciprocal criterion depends on t_s at the point)");
    Vec2 point;
    std::string why;
    if (!initial_locus_point(robot, request, loc, point, why)) return bad("OptimizeOptions::singular_auto", "'auto': " + why);
    rq.singular = point;
    po.snap = false;
  }
  Outcome best;
  if (!opt.free_ts) {
    best = solve_fixed(robot, rq, po, opt, limit, loc, track);
  } else {
    // Outer search over σ = t_s / t_f: a scan, then golden section around the best (each point one
    // inner solve; failed inner solves count as +inf).
    const double tf = rq.duration;
    int solves = 0, iters = 0, evals = 0;
    auto at = [&](double sigma, Outcome& out) {
      PlanRequest r = rq;
      r.t_cross = sigma * tf;
      tracker.now.outer += 1, tracker.now.outer_total = 20;  // 1 + 9 scanned + 2 + 8 golden-section points
      out = solve_fixed(robot, r, po, opt, limit, loc, track);
      solves += out.value.summary.solves;
      iters += out.value.summary.iterations;
      evals += out.value.summary.evaluations;
      return out.ok() ? out.value.summary.objective_final : kInf;
    };
    Outcome first;
    double fbest = at(rq.t_cross / tf, first);
    double sbest = rq.t_cross / tf;
    best = first;
    for (int i = 0; i <= 8; ++i) {
      const double sg = 0.3 + 0.05 * i;
      Outcome r;
      const double f = at(sg, r);
      if (f < fbest) fbest = f, sbest = sg, best = r;
    }
    if (std::isfinite(fbest)) {
      const double g = 0.6180339887498949;
      double lo = std::max(0.02, sbest - 0.05), hi = std::min(0.98, sbest + 0.05);
      double s1 = hi - g * (hi - lo), s2 = lo + g * (hi - lo);
      Outcome r1, r2;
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
    best.value.summary.solves = solves;
    best.value.summary.iterations = iters;
    best.value.summary.evaluations = evals;
    if (best.error.kind == OptimizeFailure::solver_failed && best.value.summary.message.empty())
      best.value.summary.message = best.error.message = "no t_s in the search range gave a feasible optimum";
  }
  OptimizeSummary& sm = best.value.summary;
  const double fs = std::max(robot.dynamics.fs1, robot.dynamics.fs2);
  if (best.error.kind == OptimizeFailure::solver_failed && limit < fs) {
    sm.message += fmt("; the torque limit %g N·m is below the Coulomb friction ", limit) +
                  fmt("max(fs1, fs2) = %g N·m, which any motion at speed must overcome", fs);
    best.error.message = sm.message;
  }
  if (best.error.kind == OptimizeFailure::solver_failed && opt.objective != Objective::time) {
    // At a fixed t_f a joint that turns by Δq from rest to rest needs a mean |q̇| of Δq / t_f and,
    // bang-bang at best, |q̈| ≥ 4 Δq / t_f² (docs/limits.md): name a limit below either.
    const IkmResult a = inverse_kinematics(robot.geometry, robot.working_mode, request.start);
    const IkmResult b = inverse_kinematics(robot.geometry, robot.working_mode, request.end);
    const double tf = request.duration;
    const Limits& l = robot.limits;
    for (int j = 0; j < 2 && a.ok() && b.ok(); ++j) {
      const double dq = std::abs(std::remainder(b.pose.q[j] - a.pose.q[j], 6.283185307179586));
      const std::string jn = std::to_string(j + 1);
      if (l.joint_velocity[j] < dq / tf)
        sm.message += "; joint " + jn + fmt(" turns by %.4g rad", dq) + fmt(" in %g s", tf) +
                      fmt(", a mean |q̇| of %.4g rad/s", dq / tf) + fmt(" above its limit %g rad/s", l.joint_velocity[j]);
      if (l.joint_acceleration[j] < 4 * dq / (tf * tf))
        sm.message += "; joint " + jn + fmt(" turns by %.4g rad", dq) + fmt(" in %g s from rest to rest", tf) +
                      fmt(", which needs |q̈| ≥ 4 Δq / t_f² = %.4g rad/s²", 4 * dq / (tf * tf)) +
                      fmt(" above its limit %g rad/s²", l.joint_acceleration[j]);
    }
    best.error.message = sm.message;
  }
  sm.limits = robot.limits;
  sm.solver = opt.solver == Solver::ipopt ? "ipopt" : "nlopt (SLSQP)";
  sm.objective = to_string(opt.objective);
  sm.objective_unit = unit_of(opt.objective);
  sm.torque_limit = limit;
  sm.grid_intervals = opt.grid_intervals;
  sm.degree = rq.degree;
  sm.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The planner's default closed form at the same t_s, t_f, for comparison.
  PlanRequest rc = request;
  rc.singular = rq.singular;  // with singular_auto: the starting locus point
  rc.degree = 0;
  const Result<Plan, PlanFailure> pc = plan(without_limits(robot), rc, po);
  if (pc.ok()) {
    const PathCheck cc0 = check_on_grid(robot, pc.value.trajectory, limit, opt.validation_rate).value;
    sm.objective_closed_form = measured(opt.objective, cc0, pc.value.trajectory.poly);
    sm.closed_form_degree = pc.value.request.degree;
  } else {
    sm.objective_closed_form = kInf;
  }
  sm.options = {{"objective", sm.objective},
                {"solver", to_string(opt.solver)},
                {"degree", std::to_string(rq.degree)},
                {"free_ts", opt.free_ts ? "true" : "false"},
                {"singular_auto", opt.singular_auto ? "true" : "false"},
                {"torque_limit", fmt("%.17g", limit)},
                {"max_iter", std::to_string(opt.max_iter)},
                {"tol", fmt("%.17g", opt.tol)},
                {"grid_intervals", std::to_string(opt.grid_intervals)},
                {"max_tighten", std::to_string(opt.max_tighten)},
                {"validation_rate", fmt("%.17g", opt.validation_rate)}};
  // The motion limits used (docs/limits.md), only the finite ones.
  const Limits& ml = robot.limits;
  auto pair = [](const std::array<double, 2>& v) { return fmt("%.17g,", v[0]) + fmt("%.17g", v[1]); };
  if (std::isfinite(ml.joint_velocity[0]) || std::isfinite(ml.joint_velocity[1]))
    sm.options.push_back({"joint_velocity_limit", pair(ml.joint_velocity)});
  if (std::isfinite(ml.joint_acceleration[0]) || std::isfinite(ml.joint_acceleration[1]))
    sm.options.push_back({"joint_acceleration_limit", pair(ml.joint_acceleration)});
  for (int j = 0; j < 2; ++j)
    if (ml.has_range(j))
      sm.options.push_back({"joint_range_" + std::to_string(j + 1), fmt("%.17g,", ml.joint_min[j]) + fmt("%.17g", ml.joint_max[j])});
  if (std::isfinite(ml.task_speed)) sm.options.push_back({"task_speed_limit", fmt("%.17g", ml.task_speed)});
  if (opt.solver == Solver::ipopt) {
    // What Ipopt ran with: the exact Hessian (SolverOptions::exact_hessian), unless an
    // --ipopt-option set it, and every option the user passed, each key once.
    std::vector<std::pair<std::string, std::string>> ipopt = {
        {"hessian_approximation", SolverOptions{}.exact_hessian ? "exact" : "limited-memory"}};
    for (const auto& kv : opt.ipopt_options) {
      auto it = std::find_if(ipopt.begin(), ipopt.end(), [&](const auto& e) { return e.first == kv.first; });
      if (it != ipopt.end()) it->second = kv.second;
      else ipopt.push_back(kv);
    }
    for (const auto& [k, v] : ipopt) sm.options.push_back({"ipopt." + k, v});
  } else {
    sm.options.push_back({"nlopt.algorithm", "LD_SLSQP"});
  }
  if (track != nullptr) {
    tracker.now.iterations = tracker.base;
    tracker.now.seconds = tracker.clock.seconds();
    opt.progress.call(tracker.now);
  }
  return best;
}

}  // namespace fivebar::problems
