// Optimised crossings (README "Optimised crossings"): model chain, derivatives, objectives against the closed form,
// Ipopt/NLopt agreement, crossing conditions, validation-grid limits, infeasibility.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <fivebar/problems/optimize.hpp>
#include "problems/point_model.hpp"
#include <fivebar/model/singularity.hpp>
#include "problems/crossing_problem.hpp"
#include "robot_fixtures.hpp"

using namespace fivebar;
using namespace fivebar::problems;

namespace {

using test::ifma;
using Outcome = Result<Optimized, OptimizeFailure>;

// The example's point is a little off the locus: every plan here snaps it.
PlanOptions snapping() {
  PlanOptions po;
  po.snap = true;
  return po;
}

// The planner's path checker with torque accounting on the 10 kHz grid (what the optimiser validates with).
Result<PathCheck, PlanFailure> check_on_grid(const Robot& r, const Trajectory& t, double limit) {
  PathCheckOptions o;
  o.torques = true;
  o.torque_limit = limit;
  return check_path(r, t, o);
}

PlanRequest example() { return PlanRequest{}; }  // the bundled example (0.1, 0.3) -> locus -> (0, 0.1)

// Another crossing of the bundled robot: a different path, crossing point snapped onto the locus.
PlanRequest other() {
  PlanRequest rq;
  rq.start = Vec2(0.08, 0.28);
  rq.singular = Vec2(0.045, 0.2);
  rq.end = Vec2(0.02, 0.12);
  rq.t_cross = 0.45;
  return rq;
}

Outcome run(const Robot& r, const PlanRequest& rq, Objective o, Solver s, double limit = -1) {
  OptimizeOptions opt;
  opt.objective = o;
  opt.solver = s;
  if (limit > 0) opt.torque_limit = limit;
  return optimize(r, rq, opt, snapping());
}

// Every crossing condition of the planner (Sec. V-A; README "Optimised crossings") in physical units.
void expect_conditions(const Plan& p) {
  const CrossingPolynomial& c = p.trajectory.poly;
  const PlanRequest& rq = p.request;
  const double tf = c.tf, ts = c.ts;
  EXPECT_LT((c.derivative(0, 0) - rq.start).norm(), 1e-8);
  EXPECT_LT((c.derivative(tf, 0) - rq.end).norm(), 1e-8);
  EXPECT_LT(c.derivative(0, 1).norm() * tf, 1e-8);   // velocities, as m per duration
  EXPECT_LT(c.derivative(tf, 1).norm() * tf, 1e-8);
  EXPECT_LT((c.derivative(ts, 0) - rq.singular).norm(), 1e-8);
  for (int k = 2; k <= 2 + rq.vanish; ++k)  // ẍ = x⃛ = x⁗ = 0 at ts (eq. 14), scaled to metres
    EXPECT_LT(c.derivative(ts, k).norm() * std::pow(tf, k), 1e-8) << "derivative " << k;
}

void expect_valid(const Robot& r, const Outcome& res, double limit) {
  ASSERT_TRUE(res.ok()) << res.value.summary.message << res.error.message;
  expect_conditions(res.value.plan);
  const Result<PathCheck, PlanFailure> g = check_on_grid(r, res.value.plan.trajectory, limit);
  EXPECT_TRUE(g.ok()) << g.error.message;
  EXPECT_EQ(g.value.crossings, 1);
  EXPECT_LE(g.value.peak_tau.maxCoeff(), limit);
  EXPECT_LT(g.value.max_cond_b, r.control.max_cond_b);
}

// Peak |τ| of the planner's default closed form at a duration (same t_s / t_f).
double closed_form_peak(const Robot& r, PlanRequest rq, double tf) {
  rq.t_cross *= tf / rq.duration;
  rq.duration = tf;
  const Result<Plan, PlanFailure> p = plan(r, rq, snapping());
  if (!p.ok()) return INFINITY;
  return check_on_grid(r, p.value.trajectory, 1e9).value.peak_tau.maxCoeff();
}

// Locus settings for the example's crossing point (its branch and angle; ±0.2 rad).
ProblemSettings locus_settings(const Robot& r, const Vec2& point) {
  ProblemSettings st;
  const NearestLocusPoint near = nearest_locus_point(r.geometry, r.working_mode, point);
  const LocusBranch branches[4] = {{false, +1}, {false, -1}, {true, +1}, {true, -1}};
  for (const LocusBranch& br : branches) {
    Pose p;
    if (locus_pose(r.geometry, r.working_mode, br, near.pose.q.x(), p) && (p.c - near.pose.c).norm() < 1e-9)
      st.branch = br;
  }
  st.locus_variable = true;
  st.q1 = near.pose.q.x();
  st.q1_min = st.q1 - 0.2;
  st.q1_max = st.q1 + 0.2;
  return st;
}

}  // namespace

TEST(LocusPoint, DerivativesMatchFiniteDifferences) {
  const Robot r = ifma();
  const ProblemSettings st = locus_settings(r, example().singular);
  for (double dq : {-0.1, 0.0, 0.1}) {
    const double q = st.q1 + dq, h = 1e-5;
    Vec2 c, dc, ddc, cp, dcp, ddcp, cm, dcm, ddcm;
    ASSERT_TRUE(locus_point(r.geometry, r.working_mode, st.branch, q, c, dc, ddc));
    ASSERT_TRUE(locus_point(r.geometry, r.working_mode, st.branch, q + h, cp, dcp, ddcp));
    ASSERT_TRUE(locus_point(r.geometry, r.working_mode, st.branch, q - h, cm, dcm, ddcm));
    EXPECT_LT((dc - (cp - cm) / (2 * h)).norm(), 1e-8);
    EXPECT_LT((ddc - (dcp - dcm) / (2 * h)).norm(), 1e-7);
    EXPECT_LT(nearest_locus_point(r.geometry, r.working_mode, c).distance, 1e-10);  // on the locus
  }
}

TEST(PointModel, ReproducesSampleAt) {
  const Robot r = ifma();
  const Result<Plan, PlanFailure> p = plan(r, example(), snapping());
  ASSERT_TRUE(p.ok());
  for (double t : {0.0, 0.1, 0.37, 0.49, 0.5, 0.51, 0.8, 1.0}) {
    Sample s;
    ASSERT_TRUE(sample_at(r, p.value.trajectory, t, s));
    const double x[2] = {s.x.x(), s.x.y()}, v[2] = {s.xd.x(), s.xd.y()}, a[2] = {s.xdd.x(), s.xdd.y()};
    PointOutputs<double> o;
    point_outputs(r, x, v, a, s.model == 1, o);
    EXPECT_NEAR(o.tau[0], s.tau.x(), 1e-9 * (1 + std::abs(s.tau.x()))) << "t = " << t;
    EXPECT_NEAR(o.tau[1], s.tau.y(), 1e-9 * (1 + std::abs(s.tau.y()))) << "t = " << t;
  }
}

// Exact derivatives of the objective and of every row against central differences.
TEST(CrossingProblem, DerivativesMatchFiniteDifferences) {
  const Robot r = ifma();
  const Result<Plan, PlanFailure> p = [&] {
    PlanRequest rq = example();
    rq.degree = 10;
    return plan(r, rq, snapping());
  }();
  ASSERT_TRUE(p.ok());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (bool locus : {false, true})
  for (Objective o : {Objective::torque, Objective::peak, Objective::time}) {
    ProblemSettings st = locus ? locus_settings(r, p.value.request.singular) : ProblemSettings{};
    st.objective = o;
    CrossingProblem prob(r, p.value, st);
    Eigen::VectorXd x = prob.initial_point();
    for (int i = 0; i < prob.num_free(); ++i) x[i] += u(rng);
    if (o == Objective::time) x[prob.num_variables() - 1] = 0.8;
    if (locus) x[prob.num_free()] += 0.03;  // move the crossing point along the locus
    const int n = prob.num_variables(), m = prob.num_constraints();
    ASSERT_EQ(m, prob.num_rows());  // no screening here: every row is checked
    Eigen::VectorXd grad(n);
    Eigen::MatrixXd jac(m, n);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jr(m, n);
    ASSERT_TRUE(prob.gradient(x.data(), grad.data()));
    ASSERT_TRUE(prob.jacobian(x.data(), jr.data()));
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      double fp = 0, fm = 0;
      Eigen::VectorXd gp(m), gm(m);
      ASSERT_TRUE(prob.objective(xp.data(), fp) && prob.objective(xm.data(), fm));
      ASSERT_TRUE(prob.constraints(xp.data(), gp.data()) && prob.constraints(xm.data(), gm.data()));
      const double fd = (fp - fm) / (2 * h);
      EXPECT_NEAR(grad[j], fd, 1e-6 * (1 + std::abs(fd))) << to_string(o) << " variable " << j;
      const Eigen::VectorXd gd = (gp - gm) / (2 * h);
      for (int row = 0; row < m; ++row)
        EXPECT_NEAR(jr(row, j), gd[row], 1e-5 * (1 + std::abs(gd[row]))) << to_string(o) << " row " << row;
    }
  }
}

// Exact Lagrangian Hessian (second-order AutoDiff) against central differences of the gradients.
TEST(CrossingProblem, HessianMatchesFiniteDifferences) {
  const Robot r = ifma();
  PlanRequest rq = example();
  rq.degree = 10;
  const Result<Plan, PlanFailure> p = plan(r, rq);
  ASSERT_TRUE(p.ok());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.02, 0.02), lam(-1.0, 1.0);
  for (bool locus : {false, true})
  for (Objective o : {Objective::torque, Objective::peak, Objective::time}) {
    ProblemSettings st = locus ? locus_settings(r, p.value.request.singular) : ProblemSettings{};
    st.objective = o;
    CrossingProblem prob(r, p.value, st);
    Eigen::VectorXd x = prob.initial_point();
    for (int i = 0; i < prob.num_free(); ++i) x[i] += u(rng);
    if (o == Objective::time) x[prob.num_variables() - 1] = 0.8;
    if (locus) x[prob.num_free()] += 0.03;
    const int n = prob.num_variables(), m = prob.num_constraints();
    Eigen::VectorXd lambda(m);
    for (int i = 0; i < m; ++i) lambda[i] = lam(rng);
    const double sigma = 0.7;
    // ∇L = σ ∇f + Jᵀ λ
    auto grad_l = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd g(n);
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j(m, n);
      EXPECT_TRUE(prob.gradient(y.data(), g.data()) && prob.jacobian(y.data(), j.data()));
      return Eigen::VectorXd(sigma * g + j.transpose() * lambda);
    };
    std::vector<double> lower(static_cast<size_t>(n * (n + 1) / 2));
    ASSERT_TRUE(prob.hessian(x.data(), sigma, lambda.data(), lower.data()));
    for (int b = 0; b < n; ++b) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[b] += h;
      xm[b] -= h;
      const Eigen::VectorXd col = (grad_l(xp) - grad_l(xm)) / (2 * h);
      for (int a = b; a < n; ++a) {
        const double exact = lower[static_cast<size_t>(a * (a + 1) / 2 + b)];
        EXPECT_NEAR(exact, col[a], 1e-5 * (1 + std::abs(col[a]))) << to_string(o) << " (" << a << ", " << b << ")";
      }
    }
  }
}

// ∫‖τ‖² below the planner's default closed form (degree 8, min ∫‖ẍ‖²). Measured on the bundled
// example: 93.32 -> 85.93 N²·m²·s (-7.9 %); the bound asks for at least 5 %.
TEST(Optimize, TorqueBelowClosedForm) {
  const Robot r = ifma();
  for (const PlanRequest& rq : {example(), other()}) {
    const Outcome res = run(r, rq, Objective::torque, Solver::nlopt);
    expect_valid(r, res, r.control.torque_limit);
    EXPECT_LT(res.value.summary.objective_final, 0.95 * res.value.summary.objective_closed_form);
    EXPECT_LE(res.value.summary.objective_final, res.value.summary.objective_initial);
  }
}

// Peak |τ| below the closed form's: bundled example 11.27 -> 9.56 N·m (-15 %); bound 10 %.
TEST(Optimize, PeakLowersThePeak) {
  const Robot r = ifma();
  for (const PlanRequest& rq : {example(), other()}) {
    const Outcome res = run(r, rq, Objective::peak, Solver::nlopt);
    expect_valid(r, res, r.control.torque_limit);
    EXPECT_LT(res.value.summary.objective_final, 0.9 * res.value.summary.objective_closed_form);
  }
}

// t_f below the shortest t_f at which the closed form still meets the limit (bisection).
TEST(Optimize, TimeBeatsShortestClosedForm) {
  const Robot r = ifma();
  const double limit = r.control.torque_limit;
  const PlanRequest rq = example();
  double lo = 0.05, hi = 1.0;  // peak(hi) ≤ limit < peak(lo)
  ASSERT_LE(closed_form_peak(r, rq, hi), limit);
  ASSERT_GT(closed_form_peak(r, rq, lo), limit);
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (closed_form_peak(r, rq, mid) <= limit ? hi : lo) = mid;
  }
  const Outcome res = run(r, rq, Objective::time, Solver::nlopt);
  expect_valid(r, res, limit);
  // Measured: closed form 0.4851 s, optimum 0.3915 s (-19 %); the bound asks for 10 %.
  EXPECT_LT(res.value.plan.trajectory.poly.tf, 0.9 * hi) << "closed form shortest t_f " << hi;
}

// One formulation, two adapters: the optima agree within 1 % of the objective.
TEST(Optimize, IpoptAndNloptAgree) {
  const Robot r = ifma();
  for (Objective o : {Objective::torque, Objective::peak, Objective::time}) {
    const Outcome a = run(r, example(), o, Solver::ipopt);
    const Outcome b = run(r, example(), o, Solver::nlopt);
    expect_valid(r, a, r.control.torque_limit);
    expect_valid(r, b, r.control.torque_limit);
    EXPECT_NEAR(a.value.summary.objective_final, b.value.summary.objective_final, 0.01 * b.value.summary.objective_final)
        << to_string(o);
  }
}

// A limit below the Coulomb friction: exit-3 material, with the worst row named.
TEST(Optimize, InfeasibleLimitFails) {
  const Robot r = ifma();
  for (Solver s : {Solver::ipopt, Solver::nlopt}) {
    const Outcome res = run(r, example(), Objective::torque, s, 2.0);
    EXPECT_EQ(res.error.kind, OptimizeFailure::solver_failed);
    EXPECT_NE(res.value.summary.most_violated.find("torque limit of joint"), std::string::npos) << res.value.summary.message;
    EXPECT_NE(res.value.summary.message.find("below the Coulomb friction"), std::string::npos) << res.value.summary.message;
  }
}

TEST(Optimize, BadOptionsAreBadInput) {
  const Robot r = ifma();
  OptimizeOptions opt;
  opt.degree = 7;
  EXPECT_EQ(optimize(r, example(), opt, snapping()).error.field, "OptimizeOptions::degree");
  opt = OptimizeOptions{};
  opt.torque_limit = 0.0;
  EXPECT_EQ(optimize(r, example(), opt, snapping()).error.field, "OptimizeOptions::torque_limit");
  EXPECT_EQ(validate(opt).error.field, "OptimizeOptions::torque_limit");  // the same rule, before any solve
  opt = OptimizeOptions{};
  opt.solver = Solver::nlopt;
  opt.ipopt_options = {{"max_iter", "3"}};
  EXPECT_EQ(validate(opt).error.field, "OptimizeOptions::ipopt_options");
  opt = OptimizeOptions{};
  opt.ipopt_options = {{"no_such_option", "1"}};
  const Outcome res = optimize(r, example(), opt, snapping());
  EXPECT_EQ(res.error.kind, OptimizeFailure::bad_input);
  EXPECT_EQ(res.error.field, "OptimizeOptions::ipopt_options");
  // A request the planner refuses is bad input, with the planner's field.
  PlanRequest far = example();
  far.start = Vec2(0.1, 0.34);
  const Outcome refused = optimize(r, far, OptimizeOptions{}, snapping());
  EXPECT_EQ(refused.error.kind, OptimizeFailure::bad_input);
  EXPECT_EQ(refused.error.field, "PlanRequest::start");
}

// --singular auto: the crossing point moves along the locus; it stays on it, every condition holds,
// and the optimum is no worse than at the fixed point (measured: 85.93 -> 83.31 N²·m²·s for torque).
TEST(Optimize, SingularAutoOnTheLocus) {
  const Robot r = ifma();
  for (Objective o : {Objective::torque, Objective::time}) {
    OptimizeOptions opt;
    opt.objective = o;
    opt.solver = Solver::nlopt;
    const Outcome fixed = optimize(r, example(), opt, snapping());
    opt.singular_auto = true;
    PlanRequest rq = example();
    rq.singular = Vec2(0.0, 0.0);  // ignored
    const Outcome b = optimize(r, rq, opt, snapping());
    expect_valid(r, b, r.control.torque_limit);
    EXPECT_LT(nearest_locus_point(r.geometry, r.working_mode, b.value.plan.request.singular).distance, 1e-9);
    EXPECT_LE(b.value.summary.objective_final, fixed.value.summary.objective_final * (1 + 1e-6)) << to_string(o);
    if (o != Objective::torque) continue;  // Ipopt's time solve takes ~1 s: agreement on torque only
    opt.solver = Solver::ipopt;
    const Outcome a = optimize(r, rq, opt, snapping());
    expect_valid(r, a, r.control.torque_limit);
    EXPECT_NEAR(a.value.summary.objective_final, b.value.summary.objective_final, 0.01 * b.value.summary.objective_final);
  }
}

// The optimiser validates with the planner's own path checker, near-graze check included: a time
// optimum whose path swings back to within cond(A) > 30 of the locus away from t_s (0.68-0.75 s,
// peak cond(A) 139) used to pass the optimiser's brute-force copy of the grid check, which had no
// graze check. It is now refused, with the planner's message. (Found by a search over 2 500
// optimisations of the bundled example: t_s = 0.24 s, degree 11, 15 N·m, time, Ipopt.)
TEST(Optimize, AnOptimumThatGrazesTheLocusIsRefused) {
  const Robot r = ifma();
  PlanRequest rq;  // the bundled example, crossing early, with the paper's ends (as found)
  rq.t_cross = 0.24;
  rq.rest_acceleration = false;
  OptimizeOptions opt;
  opt.objective = Objective::time;
  opt.solver = Solver::ipopt;
  opt.degree = 11;
  opt.torque_limit = 15.0;
  const Outcome res = optimize(r, rq, opt);
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error.kind, OptimizeFailure::solver_failed);
  const std::string& why = res.value.summary.most_violated;
  EXPECT_NE(why.find("comes close to the Type 2 locus"), std::string::npos) << why;
  EXPECT_NE(why.find("without crossing it"), std::string::npos) << why;
  // The same rule as the planner's: its closed form at this t_s is valid (no graze), so the start
  // of the optimisation passed the same checker.
  EXPECT_TRUE(plan(r, rq).ok());
}

TEST(Optimize, ProgressChangesNothing) {
  // README "Progress": iterations that only grow, from Ipopt's intermediate callback and NLopt's
  // objective count; the same optimum with or without it.
  const Robot r = ifma();
  for (Solver s : {Solver::ipopt, Solver::nlopt}) {
    const Outcome plain = run(r, example(), Objective::torque, s);
    ASSERT_TRUE(plain.ok()) << plain.error.message;
    OptimizeOptions opt;
    opt.solver = s;
    std::vector<OptimizeProgress> seen;
    opt.progress = {[&](const OptimizeProgress& p) { seen.push_back(p); }, 0.0};
    const Outcome with = optimize(r, example(), opt, snapping());
    ASSERT_TRUE(with.ok()) << with.error.message;
    ASSERT_GE(seen.size(), 2u) << to_string(s);
    for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].iterations, seen[i - 1].iterations);
    EXPECT_EQ(seen.back().iterations, with.value.summary.iterations) << to_string(s);
    EXPECT_EQ(seen.back().solves, with.value.summary.solves);
    EXPECT_EQ(seen.back().outer_total, 0);
    EXPECT_EQ(with.value.summary.objective_final, plain.value.summary.objective_final) << to_string(s);
    EXPECT_EQ(with.value.plan.trajectory.poly.cx, plain.value.plan.trajectory.poly.cx);
    EXPECT_EQ(with.value.plan.trajectory.poly.cy, plain.value.plan.trajectory.poly.cy);
  }
}
