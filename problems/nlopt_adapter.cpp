// NLopt adapter: Nlp with SLSQP; each finite bound of a row g_l ≤ g ≤ g_u becomes one
// inequality h(x) ≤ 0. And BOBYQA for a bounded black box (README "Robust crossings").
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "problems/solvers.hpp"

namespace fivebar::problems {
namespace {

struct Context {
  Nlp* p = nullptr;
  std::vector<std::pair<int, int>> rows;  // (constraint row, -1: lower bound l - g ≤ 0; +1: g - u ≤ 0)
  std::vector<double> g, jac;
  int evaluations = 0;
  bool failed = false;
  void (*on_iteration)(void*, int, double) = nullptr;
  void* context = nullptr;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  ++c.evaluations;
  double f = 0.0;
  if (!c.p->objective(x, f) || (grad != nullptr && !c.p->gradient(x, grad))) {
    c.failed = true;
    throw nlopt::forced_stop();
  }
  if (c.on_iteration != nullptr) c.on_iteration(c.context, c.evaluations, f);
  const double scale = 1.0 / c.p->objective_scale();  // O(1) objective for SLSQP's tolerances
  if (grad != nullptr)
    for (unsigned j = 0; j < n; ++j) grad[j] *= scale;
  return f * scale;
}

void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  const int mm = c.p->num_constraints();
  c.g.resize(static_cast<size_t>(mm));
  if (!c.p->constraints(x, c.g.data())) {
    c.failed = true;
    throw nlopt::forced_stop();
  }
  if (grad != nullptr) {
    c.jac.resize(static_cast<size_t>(mm) * n);
    c.p->jacobian(x, c.jac.data());
  }
  for (unsigned i = 0; i < m; ++i) {
    const auto [row, side] = c.rows[i];
    const ConstraintInfo& ci = c.p->constraint(row);
    const double gv = c.g[static_cast<size_t>(row)];
    result[i] = side < 0 ? ci.lower - gv : gv - ci.upper;
    if (grad != nullptr)
      for (unsigned j = 0; j < n; ++j) grad[i * n + j] = side * c.jac[static_cast<size_t>(row) * n + j];
  }
}

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    case nlopt::FAILURE: return "FAILURE";
    case nlopt::INVALID_ARGS: return "INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    default: return "unknown";
  }
}

}  // namespace

SolveReport solve_nlopt(Nlp& problem, const Eigen::VectorXd& x0, const SolverOptions& opt) {
  SolveReport rep;
  const unsigned n = static_cast<unsigned>(problem.num_variables());
  Context c;
  c.p = &problem;
  c.on_iteration = opt.on_iteration, c.context = opt.on_iteration_context;
  for (int r = 0; r < problem.num_constraints(); ++r) {
    const ConstraintInfo& ci = problem.constraint(r);
    if (std::isfinite(ci.lower)) c.rows.push_back({r, -1});
    if (std::isfinite(ci.upper)) c.rows.push_back({r, +1});
  }
  nlopt::opt o(nlopt::LD_SLSQP, n);
  Eigen::VectorXd lo, up;
  problem.bounds(lo, up);
  o.set_lower_bounds(std::vector<double>(lo.data(), lo.data() + n));
  o.set_upper_bounds(std::vector<double>(up.data(), up.data() + n));
  o.set_min_objective(objective, &c);
  o.add_inequality_mconstraint(constraints, &c, std::vector<double>(c.rows.size(), opt.constraint_tol));
  // No ftol: SLSQP can take a step that changes only the other variables (f unchanged, e.g. t_f in
  // the time objective) and NLopt would call that converged. Stop on the step size instead.
  o.set_ftol_rel(0.0);
  o.set_xtol_rel(opt.tol);
  o.set_maxeval(20 * opt.max_iter);
  std::vector<double> x(x0.data(), x0.data() + n);
  double f = 0.0;
  nlopt::result r = nlopt::FAILURE;
  try {
    r = o.optimize(x, f);
    rep.status = result_name(r);
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED;
    rep.status = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    r = nlopt::FORCED_STOP;
    rep.status = "FORCED_STOP";
  } catch (const std::exception& e) {
    r = nlopt::FAILURE;
    rep.status = std::string("FAILURE (") + e.what() + ")";
  }
  rep.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  rep.evaluations = c.evaluations;
  rep.iterations = c.evaluations;
  // SLSQP reports success on the tolerances; ROUNDOFF_LIMITED is accepted when x is feasible (checked
  // by the caller on the grids anyway).
  rep.converged = !c.failed && (r == nlopt::SUCCESS || r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED ||
                                r == nlopt::ROUNDOFF_LIMITED);
  if (rep.converged) {
    const double v = problem.working_set_violation(x.data());
    if (v > 1e3 * opt.constraint_tol) rep.converged = false, rep.status += " (infeasible point)";
  }
  problem.objective(x.data(), rep.objective);  // unscaled
  rep.message = rep.converged ? "optimal point found" : "NLopt SLSQP stopped with " + rep.status;
  return rep;
}

namespace {
struct BoxContext {
  BlackBox* f = nullptr;
  int evaluations = 0;
};
double box_value(unsigned, const double* x, double*, void* data) {
  BoxContext& c = *static_cast<BoxContext*>(data);
  ++c.evaluations;
  return c.f->value(x);
}
}  // namespace

SolveReport solve_bobyqa(BlackBox& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, const BoxSolverOptions& opt) {
  SolveReport rep;
  const unsigned n = static_cast<unsigned>(x0.size());
  BoxContext c{&f, 0};
  nlopt::opt o(nlopt::LN_BOBYQA, n);
  o.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
  o.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
  o.set_min_objective(box_value, &c);
  o.set_xtol_abs(opt.x_tolerance);
  o.set_ftol_abs(1e-9);
  o.set_maxeval(opt.max_evaluations);
  o.set_maxtime(opt.max_seconds);
  o.set_initial_step(opt.initial_step);
  std::vector<double> x(x0.data(), x0.data() + n);
  double v = 0.0;
  nlopt::result r = nlopt::FAILURE;
  try {
    r = o.optimize(x, v);
    rep.status = result_name(r);
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED, rep.status = "ROUNDOFF_LIMITED";
  } catch (const std::exception& e) {
    r = nlopt::FAILURE, rep.status = std::string("FAILURE (") + e.what() + ")";
  }
  rep.x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  rep.objective = v;
  rep.evaluations = rep.iterations = c.evaluations;
  rep.converged = r == nlopt::XTOL_REACHED || r == nlopt::FTOL_REACHED || r == nlopt::SUCCESS;
  rep.message = rep.converged ? "converged" : "NLopt BOBYQA stopped with " + rep.status;
  return rep;
}

}  // namespace fivebar::problems
