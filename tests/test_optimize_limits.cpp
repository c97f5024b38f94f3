// Motion limits in the optimiser (issue 17, docs/limits.md): the limit rows' exact derivatives, and
// optima for every objective checked against the limits (|q̇|, |q̈|, |ẋ|, joint range) on the 10 kHz
// grid and at the worst point between grid nodes, by sampling the trajectory (sample_at).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <fivebar/problems/optimize.hpp>
#include <fivebar/trajectory/trajectory.hpp>
#include "problems/crossing_problem.hpp"
#include "problems/point_model.hpp"
#include "robot_fixtures.hpp"

using namespace fivebar;
using namespace fivebar::problems;

namespace {

using test::ifma;
using Outcome = Result<Optimized, OptimizeFailure>;

PlanOptions snapping() {
  PlanOptions po;
  po.snap = true;  // the example's point is a little off the locus
  return po;
}

Outcome run(const Robot& r, Objective o, Solver s = Solver::ipopt) {
  OptimizeOptions opt;
  opt.objective = o;
  opt.solver = s;
  return optimize(r, PlanRequest{}, opt, snapping());
}

constexpr double kRate = 1e4;  // Hz, the validation grid (kMinGridRate)
constexpr double kPi = 3.14159265358979323846;

// What a limit bounds in a sample: |q̇_j| (what = 0), |q̈_j| (1), |ẋ| (2, j ignored), or the
// distance of q_j from the middle of its range modulo 2π (3; 0 without a range).
double bounded(const Robot& r, const Sample& s, int what, int j) {
  switch (what) {
    case 0: return std::abs(s.qd[j]);
    case 1: return std::abs(s.qdd[j]);
    case 2: return s.xd.norm();
    default:
      if (!r.limits.has_range(j)) return 0.0;
      return std::abs(std::remainder(s.q[j] - 0.5 * (r.limits.joint_min[j] + r.limits.joint_max[j]), 2 * kPi));
  }
}
double bounded_at(const Robot& r, const Trajectory& t, double time, int what, int j) {
  Sample s;
  EXPECT_TRUE(sample_at(r, t, time, s)) << "t = " << time;
  return bounded(r, s, what, j);
}

// Peaks of those on the 10 kHz grid and, around each grid maximum, the largest value in its two
// neighbouring grid intervals scanned every 1e-7 s.
struct Peaks {
  double grid[4][2] = {};     // [what][joint]
  double between[4][2] = {};  // [what][joint]
};
Peaks peaks_of(const Robot& r, const Trajectory& t) {
  Peaks p;
  // The path checker's grid: t_f / n with n = ceil(t_f · 10 kHz) (planner/check.cpp).
  const double tf = t.poly.tf;
  const long n = static_cast<long>(std::ceil(tf * kRate));
  std::vector<double> times;
  for (long k = 0; k <= n; ++k) times.push_back(tf * k / n);
  size_t at[4][2] = {};
  Sample smp;
  for (size_t k = 0; k < times.size(); ++k) {
    EXPECT_TRUE(sample_at(r, t, times[k], smp)) << "t = " << times[k];
    for (int what = 0; what < 4; ++what)
      for (int j = 0; j < 2; ++j) {
        const double v = bounded(r, smp, what, j);
        if (v > p.grid[what][j]) p.grid[what][j] = v, at[what][j] = k;
      }
  }
  for (int what = 0; what < 4; ++what)
    for (int j = 0; j < 2; ++j) {
      const size_t a = at[what][j];
      const double lo = times[a > 0 ? a - 1 : 0], hi = times[std::min(a + 1, times.size() - 1)];
      double best = p.grid[what][j];
      for (double s = lo; s <= hi; s += 1e-7) best = std::max(best, bounded_at(r, t, s, what, j));
      p.between[what][j] = best;
    }
  return p;
}

// The bundled robot with joint velocity and acceleration limits at `fv`, `fa` of the peaks of a
// reference trajectory (measured here, so the limits bind by construction); 0: no such limit.
Robot limited(const Trajectory& ref, double fv, double fa) {
  Robot r = ifma();
  const Peaks p = peaks_of(r, ref);
  for (int j = 0; j < 2; ++j) {
    if (fv > 0) r.limits.joint_velocity[j] = fv * p.between[0][j];
    if (fa > 0) r.limits.joint_acceleration[j] = fa * p.between[1][j];
  }
  return r;
}

// (a) the path checker passes, (b) every 10 kHz grid point and (c) the worst point between grid
// nodes keep |q̇_i|, |q̈_i| within the limits. Returns the peaks.
Peaks expect_within_limits(const Robot& r, const Outcome& res) {
  EXPECT_TRUE(res.ok()) << res.value.summary.message << " / " << res.error.message;
  const Trajectory& t = res.value.plan.trajectory;
  PathCheckOptions o;
  o.torques = true;
  o.torque_limit = r.control.torque_limit;
  const Result<PathCheck, PlanFailure> chk = check_path(r, t, o);
  EXPECT_TRUE(chk.ok()) << chk.error.message;
  EXPECT_EQ(chk.value.crossings, 1);
  EXPECT_LE(chk.value.peak_tau.maxCoeff(), r.control.torque_limit);
  const Peaks p = peaks_of(r, t);
  const OptimizeSummary& sm = res.value.summary;
  EXPECT_TRUE(sm.limits_checked);
  // The summary reports the checker's peaks: for a limited quantity, the grid's maximum (the
  // checker refines only those; an unlimited one's peak is that of its coarser nodes).
  for (int j = 0; j < 2; ++j) {
    if (std::isfinite(r.limits.joint_velocity[j])) {
      EXPECT_NEAR(sm.peak_qd[j], p.grid[0][j], 1e-12 * (1 + p.grid[0][j]));
    }
    if (std::isfinite(r.limits.joint_acceleration[j])) {
      EXPECT_NEAR(sm.peak_qdd[j], p.grid[1][j], 1e-12 * (1 + p.grid[1][j]));
    }
  }
  for (int j = 0; j < 2; ++j) {
    EXPECT_LE(p.grid[0][j], r.limits.joint_velocity[j]) << "joint " << j + 1;
    EXPECT_LE(p.grid[1][j], r.limits.joint_acceleration[j]) << "joint " << j + 1;
    EXPECT_LE(p.between[0][j], r.limits.joint_velocity[j]) << "joint " << j + 1;
    EXPECT_LE(p.between[1][j], r.limits.joint_acceleration[j]) << "joint " << j + 1;
    const double half = 0.5 * (r.limits.joint_max[j] - r.limits.joint_min[j]);
    if (r.limits.has_range(j)) {
      EXPECT_LE(p.grid[3][j], half) << "joint " << j + 1;
      EXPECT_LE(p.between[3][j], half) << "joint " << j + 1;
    }
  }
  EXPECT_LE(p.grid[2][0], r.limits.task_speed);
  EXPECT_LE(p.between[2][0], r.limits.task_speed);
  return p;
}

// The planner's default closed form of the bundled example (degree 10, min ∫‖ẍ‖²) and its peaks.
Trajectory closed_form() {
  const Result<Plan, PlanFailure> p = plan(ifma(), PlanRequest{}, snapping());
  EXPECT_TRUE(p.ok()) << p.error.message;
  return p.value.trajectory;
}

// Largest peak / limit over both joints of |q̇| (what = 0) or |q̈| (what = 1).
double worst_ratio(const Robot& r, const Peaks& p, int what) {
  double w = 0;
  for (int j = 0; j < 2; ++j)
    w = std::max(w, p.between[what][j] / (what == 0 ? r.limits.joint_velocity[j] : r.limits.joint_acceleration[j]));
  return w;
}

}  // namespace

// The joint rates and range cosines the rows bound are sample_at's q̇, q̈, q, |ẋ|.
TEST(OptimizeLimits, PointOutputsReproduceSampleAtRates) {
  Robot r = ifma();
  r.limits.joint_min = {0.5, 1.0};
  r.limits.joint_max = {2.5, 3.0};
  const Trajectory t = closed_form();
  for (double time : {0.0, 0.1, 0.37, 0.49, 0.5, 0.51, 0.8, 1.0}) {
    Sample s;
    ASSERT_TRUE(sample_at(r, t, time, s));
    const double x[2] = {s.x.x(), s.x.y()}, v[2] = {s.xd.x(), s.xd.y()}, a[2] = {s.xdd.x(), s.xdd.y()};
    PointOutputs<double> o;
    point_outputs(r, x, v, a, s.model == 1, o);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(o.qd[j], s.qd[j], 1e-9 * (1 + std::abs(s.qd[j]))) << "t = " << time;
      EXPECT_NEAR(o.qdd[j], s.qdd[j], 1e-9 * (1 + std::abs(s.qdd[j]))) << "t = " << time;
      const double mid = 0.5 * (r.limits.joint_min[j] + r.limits.joint_max[j]);
      EXPECT_NEAR(o.range_cos[j], std::cos(s.q[j] - mid), 1e-12) << "t = " << time;
    }
    EXPECT_NEAR(o.speed2, s.xd.squaredNorm(), 1e-15);
  }
}

// Exact Jacobian and Lagrangian Hessian of the limit rows against central differences, as in
// tests/test_problems.cpp (CrossingProblem.DerivativesMatchFiniteDifferences, HessianMatches...),
// with multipliers on the limit rows only so that their second derivatives are what is tested.
TEST(OptimizeLimits, LimitRowDerivativesMatchFiniteDifferences) {
  const Trajectory t = closed_form();
  Robot r = limited(t, 0.8, 0.8);
  r.limits.joint_min = {0.5, -0.5};
  r.limits.joint_max = {2.5, 2.8};
  r.limits.task_speed = 0.5;
  PlanRequest rq;
  rq.degree = 10;
  const Result<Plan, PlanFailure> p = plan(ifma(), rq, snapping());
  ASSERT_TRUE(p.ok());
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.02, 0.02), lam(-1.0, 1.0);
  for (Objective o : {Objective::torque, Objective::peak, Objective::time}) {
    ProblemSettings st;
    st.objective = o;
    st.limits = r.limits;
    CrossingProblem prob(r, p.value, st);
    Eigen::VectorXd x = prob.initial_point();
    for (int i = 0; i < prob.num_free(); ++i) x[i] += u(rng);
    if (o == Objective::time) x[prob.num_variables() - 1] = 0.8;
    const int n = prob.num_variables(), m = prob.num_constraints();
    ASSERT_EQ(m, prob.num_rows());
    std::vector<int> rows;
    for (int row = 0; row < m; ++row) {
      const ConstraintKind k = prob.row(row).kind;
      if (k == ConstraintKind::joint_velocity || k == ConstraintKind::joint_acceleration ||
          k == ConstraintKind::joint_range || k == ConstraintKind::task_speed)
        rows.push_back(row);
    }
    ASSERT_EQ(rows.size(), 201u * 7u);  // per grid point: 2 velocity, 2 acceleration, 2 range, 1 speed
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    RowMajor jr(m, n);
    ASSERT_TRUE(prob.jacobian(x.data(), jr.data()));
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
    for (int row : rows) lambda[row] = lam(rng);
    // ∇(λᵀ g) over the limit rows.
    auto grad_l = [&](const Eigen::VectorXd& y) {
      RowMajor j(m, n);
      EXPECT_TRUE(prob.jacobian(y.data(), j.data()));
      return Eigen::VectorXd(j.transpose() * lambda);
    };
    std::vector<double> lower(static_cast<size_t>(n * (n + 1) / 2));
    ASSERT_TRUE(prob.hessian(x.data(), 0.0, lambda.data(), lower.data()));
    for (int b = 0; b < n; ++b) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[b] += h;
      xm[b] -= h;
      Eigen::VectorXd gp(m), gm(m);
      ASSERT_TRUE(prob.constraints(xp.data(), gp.data()) && prob.constraints(xm.data(), gm.data()));
      const Eigen::VectorXd gd = (gp - gm) / (2 * h);
      for (int row : rows)
        EXPECT_NEAR(jr(row, b), gd[row], 1e-5 * (1 + std::abs(gd[row]))) << to_string(o) << " row " << row << " variable " << b;
      const Eigen::VectorXd col = (grad_l(xp) - grad_l(xm)) / (2 * h);
      for (int a = b; a < n; ++a) {
        const double exact = lower[static_cast<size_t>(a * (a + 1) / 2 + b)];
        EXPECT_NEAR(exact, col[a], 1e-5 * (1 + std::abs(col[a]))) << to_string(o) << " (" << a << ", " << b << ")";
      }
    }
  }
}

// Torque and peak objectives (fixed t_f = 1 s) under |q̈_i| ≤ 75 % of the closed form's peak
// (7.79, 9.15 rad/s² -> 5.84, 6.86): the closed-form start breaks the limit; the unconstrained
// optima break it more (peaks 13.9, 20.3 and 21.7, 16.5 rad/s²), so the limit must be active at
// the constrained optimum (measured: 0.999 of it, the 1e-3 margin of one grid tightening), and
// the objective costs more than without it (measured 86.61 -> 90.67 N²·m²·s, 9.875 -> 11.54 N·m,
// Ipopt and SLSQP alike to 1e-6).
TEST(OptimizeLimits, TorqueAndPeakUnderAnAccelerationLimit) {
  const Trajectory cf = closed_form();
  const Robot r = limited(cf, 0, 0.75);
  for (Objective o : {Objective::torque, Objective::peak}) {
    const Outcome free = run(ifma(), o);
    ASSERT_TRUE(free.ok()) << free.error.message;
    EXPECT_GT(worst_ratio(r, peaks_of(r, free.value.plan.trajectory), 1), 1.0) << to_string(o);
    double f[2] = {};
    for (Solver s : {Solver::ipopt, Solver::nlopt}) {
      const Outcome res = run(r, o, s);
      const Peaks p = expect_within_limits(r, res);
      EXPECT_GT(worst_ratio(r, p, 1), 0.99) << to_string(o) << " " << to_string(s);
      EXPECT_GT(res.value.summary.objective_final, free.value.summary.objective_final) << to_string(o);
      EXPECT_NE(res.value.summary.full_report().find("qdd1 limit"), std::string::npos);
      f[s == Solver::nlopt] = res.value.summary.objective_final;
    }
    EXPECT_NEAR(f[0], f[1], 0.01 * f[1]) << to_string(o);  // one formulation, two adapters
  }
}

// The same under |q̇_i| ≤ 80 % of the closed form's peak (1.059, 1.324 -> 0.847, 1.059 rad/s). A
// velocity limit trades against acceleration at fixed t_f (a rest-to-rest move over Δq needs a
// peak |q̇| > Δq / t_f, approached only with a flat-topped profile); with the default degree 12
// (3 free coefficients per axis) Ipopt finds 85 % feasible and 80 % locally infeasible, so this
// test gives the optimiser degree 14 (measured: 93.36 -> 92.84 N²·m²·s, 11.58 -> 9.688 N·m).
TEST(OptimizeLimits, TorqueAndPeakUnderAVelocityLimit) {
  const Trajectory cf = closed_form();
  const Robot r = limited(cf, 0.8, 0);
  for (Objective o : {Objective::torque, Objective::peak}) {
    double f[2] = {};
    for (Solver s : {Solver::ipopt, Solver::nlopt}) {
      OptimizeOptions opt;
      opt.objective = o;
      opt.solver = s;
      opt.degree = 14;
      const Outcome res = optimize(r, PlanRequest{}, opt, snapping());
      const Peaks p = expect_within_limits(r, res);
      EXPECT_GT(worst_ratio(r, p, 0), 0.99) << to_string(o) << " " << to_string(s);
      f[s == Solver::nlopt] = res.value.summary.objective_final;
    }
    EXPECT_NEAR(f[0], f[1], 0.01 * f[1]) << to_string(o);
  }
}

// Time-optimal under velocity and acceleration limits together (issue 17): limits at 75 % of the
// unconstrained time optimum's peaks (measured t_f 0.4085 s; |q̇| 2.54, 2.56 rad/s, |q̈| 135, 101
// rad/s²). The optimum is longer, at least one limit is active (within 1 %; measured: |q̇| at
// 0.999), and it is no longer than the unconstrained optimum's path slowed until it meets both
// (q̇ ∝ 1/t_f, q̈ ∝ 1/t_f² at a fixed path: t_f / 0.75 = 0.5446 s), which is feasible since
// slowing lowers every torque of this path; measured 0.5310 s.
TEST(OptimizeLimits, TimeOptimalUnderVelocityAndAccelerationLimits) {
  const Outcome free = run(ifma(), Objective::time);
  ASSERT_TRUE(free.ok()) << free.error.message;
  const double tf_free = free.value.plan.trajectory.poly.tf;
  const Robot r = limited(free.value.plan.trajectory, 0.75, 0.75);
  for (Solver s : {Solver::ipopt, Solver::nlopt}) {
    const Outcome res = run(r, Objective::time, s);
    const Peaks p = expect_within_limits(r, res);
    const double tf = res.value.plan.trajectory.poly.tf;
    EXPECT_GT(tf, tf_free) << to_string(s);
    EXPECT_LT(tf, tf_free / 0.75) << to_string(s);
    EXPECT_GT(std::max(worst_ratio(r, p, 0), worst_ratio(r, p, 1)), 0.99) << to_string(s);
  }
}

// A velocity limit below the mean speed a joint needs at fixed t_f cannot be met by any path: the
// solver fails, the worst row and the message name the limit and the physics.
TEST(OptimizeLimits, AnImpossibleVelocityLimitIsNamed) {
  Robot r = ifma();
  const PlanRequest rq;
  const IkmResult a = inverse_kinematics(r.geometry, r.working_mode, rq.start);
  const IkmResult b = inverse_kinematics(r.geometry, r.working_mode, rq.end);
  ASSERT_TRUE(a.ok() && b.ok());
  for (int j = 0; j < 2; ++j) r.limits.joint_velocity[j] = 0.5 * std::abs(b.pose.q[j] - a.pose.q[j]) / rq.duration;
  const Outcome res = run(r, Objective::torque);
  ASSERT_EQ(res.error.kind, OptimizeFailure::solver_failed);
  EXPECT_NE(res.value.summary.most_violated.find("velocity limit"), std::string::npos) << res.value.summary.most_violated;
  EXPECT_NE(res.error.message.find("a mean |q̇| of"), std::string::npos) << res.error.message;
}

// Time-optimal under a task-space speed limit (75 % of the unconstrained time optimum's peak
// |ẋ|, 0.8785 -> 0.6589 m/s) and, separately, joint ranges: the closed form's ranges of q1, q2
// widened by 0.01 rad ([1.1676, 1.6193], [1.0067, 1.5283] rad), which the unconstrained time
// optimum leaves (q1 up to 1.7177 rad). Both optima are longer than the unconstrained one and
// touch their limit (measured: |ẋ| at 0.999 of it, t_f 0.4153 s; q1 within 4.4e-7 rad of its
// bound, t_f 0.4195 s); grid and between-node scans keep them inside (a quadratic maximum of q
// between nodes 100 µs apart exceeds the grid's by at most |q̈| (50 µs)² / 2 ≈ 1.3e-7 rad at
// |q̈| ≤ 100 rad/s², which the scan checks rather than assumes).
TEST(OptimizeLimits, TimeOptimalUnderTaskSpeedOrJointRanges) {
  const Robot plain = ifma();
  const Outcome free = run(plain, Objective::time);
  ASSERT_TRUE(free.ok()) << free.error.message;
  const double tf_free = free.value.plan.trajectory.poly.tf;
  const Peaks pf = peaks_of(plain, free.value.plan.trajectory);
  Robot fast = ifma();
  fast.limits.task_speed = 0.75 * pf.between[2][0];
  const Outcome a = run(fast, Objective::time);
  const Peaks pa = expect_within_limits(fast, a);
  EXPECT_GT(a.value.plan.trajectory.poly.tf, tf_free);
  EXPECT_GT(pa.between[2][0], 0.99 * fast.limits.task_speed);
  EXPECT_NEAR(a.value.summary.peak_speed, pa.grid[2][0], 1e-12);
  // The ranges of the closed form's q1, q2 on a fine scan.
  const Trajectory cf = closed_form();
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  Sample s;
  for (int k = 0; k <= 10000; ++k) {
    ASSERT_TRUE(sample_at(plain, cf, cf.poly.tf * k / 10000, s));
    for (int j = 0; j < 2; ++j) lo[j] = std::min(lo[j], s.q[j]), hi[j] = std::max(hi[j], s.q[j]);
  }
  Robot ranged = ifma();
  for (int j = 0; j < 2; ++j) ranged.limits.joint_min[j] = lo[j] - 0.01, ranged.limits.joint_max[j] = hi[j] + 0.01;
  const Peaks pr = peaks_of(ranged, free.value.plan.trajectory);  // the free optimum leaves the range
  EXPECT_GT(pr.grid[3][0], 0.5 * (ranged.limits.joint_max[0] - ranged.limits.joint_min[0]));
  const Outcome b = run(ranged, Objective::time);
  const Peaks pb = expect_within_limits(ranged, b);
  EXPECT_GT(b.value.plan.trajectory.poly.tf, tf_free);
  const Vec2 margin = b.value.summary.min_range_margin;
  EXPECT_LT(std::min(margin[0], margin[1]), 0.01 * 0.5 * (ranged.limits.joint_max[0] - ranged.limits.joint_min[0]));
  for (int j = 0; j < 2; ++j)  // the checker's margin is the grid's
    EXPECT_NEAR(margin[j], 0.5 * (ranged.limits.joint_max[j] - ranged.limits.joint_min[j]) - pb.grid[3][j], 1e-12);
}
