// Ipopt adapter: the problem (Nlp) as a TNLP with a dense Jacobian and an exact or limited-memory Hessian.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>

#include "problems/solvers.hpp"

namespace fivebar::problems {
namespace {

using Ipopt::Index;
using Ipopt::Number;

double to_ipopt(double b) {
  if (b == std::numeric_limits<double>::infinity()) return 1e20;
  if (b == -std::numeric_limits<double>::infinity()) return -1e20;
  return b;
}

class Tnlp : public Ipopt::TNLP {
 public:
  Tnlp(Nlp& p, const Eigen::VectorXd& x0, const SolveReport* warm, const SolverOptions& o)
      : p_(p), x0_(x0), x_(x0), warm_(warm), on_iteration_(o.on_iteration), context_(o.on_iteration_context) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.num_variables();
    m = p_.num_constraints();
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    Eigen::VectorXd lo, up;
    p_.bounds(lo, up);
    for (Index i = 0; i < n; ++i) xl[i] = to_ipopt(lo[i]), xu[i] = to_ipopt(up[i]);
    for (Index r = 0; r < m; ++r) {
      const ConstraintInfo& c = p_.constraint(r);
      gl[r] = to_ipopt(c.lower);
      gu[r] = to_ipopt(c.upper);
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* zl, Number* zu, Index m,
                          bool init_lambda, Number* lambda) override {
    if ((init_z || init_lambda) && warm_ == nullptr) return false;
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    if (init_z)
      for (Index i = 0; i < n; ++i) zl[i] = warm_->z_lower[i], zu[i] = warm_->z_upper[i];
    if (init_lambda)
      for (Index r = 0; r < m; ++r) lambda[r] = warm_->lambda[p_.global_row(r)];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    ++evaluations_;
    return p_.objective(x, f);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override { return p_.gradient(x, g); }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override { return p_.constraints(x, g); }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      for (Index r = 0, k = 0; r < m; ++r)
        for (Index c = 0; c < n; ++c, ++k) irow[k] = r, jcol[k] = c;
      return true;
    }
    return p_.jacobian(x, values);
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      for (Index a = 0, k = 0; a < n; ++a)
        for (Index b = 0; b <= a; ++b, ++k) irow[k] = a, jcol[k] = b;
      return true;
    }
    return p_.hessian(x, obj_factor, lambda, values);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (on_iteration_ != nullptr) on_iteration_(context_, iter, obj);
    return true;  // never stops the solve
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* zl, const Number* zu, Index m,
                         const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    zl_ = Eigen::Map<const Eigen::VectorXd>(zl, n);
    zu_ = Eigen::Map<const Eigen::VectorXd>(zu, n);
    lambda_ = Eigen::VectorXd::Zero(p_.num_rows());
    for (Index r = 0; r < m; ++r) lambda_[p_.global_row(r)] = lambda[r];
    objective_ = obj;
  }

  Nlp& p_;
  Eigen::VectorXd x0_, x_, zl_, zu_, lambda_;
  const SolveReport* warm_ = nullptr;
  void (*on_iteration_)(void*, int, double) = nullptr;
  void* context_ = nullptr;
  double objective_ = 0.0;
  int evaluations_ = 0;
};

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown";
}

// Sets a user option after checking it against Ipopt's registered options (a failed Set* prints
// to standard output, which may be the trajectory: `-o -`). Numbers are decimal, as everywhere.
std::string set_option(Ipopt::IpoptApplication& app, const std::string& key, const std::string& value) {
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app.RegOptions()->GetOption(key);
  if (!IsValid(reg)) return "is not an Ipopt option";
  Ipopt::OptionsList& o = *app.Options();
  const char* b = value.data();
  const char* e = b + value.size();
  switch (reg->Type()) {
    case Ipopt::OT_Integer: {
      long long iv = 0;
      const auto r = std::from_chars(b, e, iv);
      if (r.ec != std::errc() || r.ptr != e || iv < std::numeric_limits<Index>::min() ||
          iv > std::numeric_limits<Index>::max())
        return "needs a whole number";
      if (!reg->IsValidIntegerSetting(static_cast<Index>(iv))) return "is outside the option's range";
      return o.SetIntegerValue(key, static_cast<Index>(iv)) ? "" : "was refused by Ipopt";
    }
    case Ipopt::OT_Number: {
      double dv = 0;
      const auto r = std::from_chars(b, e, dv, std::chars_format::general);
      if (r.ec != std::errc() || r.ptr != e || !std::isfinite(dv)) return "needs a finite decimal number";
      if (!reg->IsValidNumberSetting(dv)) return "is outside the option's range";
      return o.SetNumericValue(key, dv) ? "" : "was refused by Ipopt";
    }
    case Ipopt::OT_String:
      if (!reg->IsValidStringSetting(value)) return "is not one of the option's values";
      return o.SetStringValue(key, value) ? "" : "was refused by Ipopt";
    default: return "has a type this tool does not set";
  }
}

// Debian's MUMPS (Ipopt's linear solver) keeps Fortran module state: two solves at once corrupt
// it (a batch with --jobs 2 crashed). Ipopt solves run one at a time; NLopt ones need no lock.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

SolveReport solve_ipopt(Nlp& problem, const Eigen::VectorXd& x0, const SolverOptions& opt) {
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  SolveReport rep;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetStringValue("sb", "yes");  // no banner
  o.SetIntegerValue("print_level", 0);
  // No iterative refinement unless the residual asks for it (max_refinement_steps): most of
  // MUMPS's cost here is per solve call, and the optimum is the same (bench/README.md "Issue 15").
  o.SetIntegerValue("min_refinement_steps", 0);
  o.SetStringValue("hessian_approximation", opt.exact_hessian ? "exact" : "limited-memory");
  o.SetNumericValue("tol", opt.tol);
  // The feedforward model switch (cond(A) threshold) makes the objective piecewise smooth: the
  // dual infeasibility stalls near 1e-6 of the scaled objective, so accept a few such iterates.
  o.SetNumericValue("acceptable_tol", 100 * opt.tol);
  o.SetIntegerValue("acceptable_iter", 5);
  o.SetNumericValue("obj_scaling_factor", 1.0 / problem.objective_scale());
  o.SetNumericValue("constr_viol_tol", opt.constraint_tol);
  o.SetIntegerValue("max_iter", opt.max_iter);
  const bool warm = opt.warm != nullptr && opt.warm->lambda.size() == problem.num_rows() &&
                    opt.warm->z_lower.size() == problem.num_variables();
  if (warm) {  // re-solve near the last optimum: keep its multipliers and a small barrier
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("mu_init", 1e-6);
    o.SetNumericValue("warm_start_bound_push", 1e-9);
    o.SetNumericValue("warm_start_slack_bound_push", 1e-9);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-9);
  }
  for (const auto& [k, v] : opt.ipopt_options)
    if (const std::string why = set_option(*app, k, v); !why.empty()) {
      rep.bad_option = true;
      rep.status = "Invalid_Option";
      rep.message = "'" + k + "=" + v + "': " + k + " " + why;
      return rep;
    }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    rep.bad_option = true;
    rep.status = "Invalid_Option";
    rep.message = "Ipopt failed to initialise with the options given";
    return rep;
  }
  Ipopt::SmartPtr<Tnlp> nlp = new Tnlp(problem, x0, warm ? opt.warm : nullptr, opt);
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  rep.status = status_name(st);
  rep.converged = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
  if (st == Ipopt::Invalid_Option) {  // accepted by name and type, refused when used (a linear solver not installed)
    rep.bad_option = true;
    std::string given;
    for (const auto& [k, v] : opt.ipopt_options) given += (given.empty() ? "" : ", ") + k + "=" + v;
    rep.message = "Ipopt cannot solve with the options given (" + (given.empty() ? std::string("none") : given) +
                  "): a value Ipopt knows but cannot use here, such as a linear solver that is not installed";
  }
  rep.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  rep.evaluations = nlp->evaluations_;
  rep.x = nlp->x_;
  rep.z_lower = nlp->zl_;
  rep.z_upper = nlp->zu_;
  rep.lambda = nlp->lambda_;
  rep.objective = nlp->objective_;
  if (!rep.bad_option) rep.message = rep.converged ? "optimal point found" : "Ipopt stopped with " + rep.status;
  return rep;
}

}  // namespace fivebar::problems
