// One nonlinear program for optimised crossings (README "Optimised crossings"), shared by the Ipopt and NLopt adapters.
//
// Equalities are eliminated: the crossing conditions E c = r of planner/crossing_polynomial.hpp
// (boundary conditions, crossing point, criterion and its derivatives) hold for every iterate
// through the null-space parametrisation c = c_p + N z, with c_p the planner's closed form
// (minimum ∫‖ẍ‖²) and N an orthonormal basis of ker E. Start and end are at rest, so E and r do
// not depend on t_f at fixed t_s / t_f: the duration is a pure time scaling of the same path
// (v ∝ 1/t_f, ẍ ∝ 1/t_f²) and enters with exact derivatives.
//
// Variables: z (the free coefficients, both axes), then t_f (objective time), then the epigraph
// bound p (objective peak). Inequalities on a uniform grid of the path: |τ_i| ≤ limit (or ≤ p),
// sin² of both elbow angles ≥ 1 / max_cond_b² (Type 1 clearance, which also keeps the path inside
// the reachable annuli), and sign(det A) = the start's mode before t_s and the end's after it
// (exactly one Type 2 crossing, at t_s). Derivatives are exact (AutoDiff through the model).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include <fivebar/model/robot.hpp>
#include <fivebar/model/singularity.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/problems/optimize.hpp>

#include "problems/solvers.hpp"

namespace fivebar::problems {


struct ProblemSettings {
  Objective objective = Objective::torque;
  double torque_limit = 20.0;   // N·m imposed on the grid (may be tightened below the user's limit)
  double min_sin2 = 0.01;       // 1 / max_cond_b²
  int grid_intervals = 200;     // uniform grid of the optimisation constraints and quadrature
  double tf_min = 0.05, tf_max = 3600.0;  // s, bounds of t_f for the time objective
  // --singular auto: the crossing point is the locus point of `branch` at the angle q1 (a decision
  // variable in [q1_min, q1_max]; model/singularity.hpp locus_pose). wp-zero criterion only.
  bool locus_variable = false;
  LocusBranch branch;
  double q1 = 0.0, q1_min = 0.0, q1_max = 0.0;  // rad
  // Motion limits imposed on the grid (docs/limits.md): a row per finite limit and grid point.
  // optimize() passes the robot's and tightens them like the torque limit; default none.
  Limits limits;
};

// Locus point of `br` at q1 and its first two derivatives in q1 (B on its circle, D by the circle
// intersection of locus_pose, both differentiated through the two distance constraints).
bool locus_point(const Geometry& g, WorkingMode mode, LocusBranch br, double q1, Vec2& c, Vec2& dc, Vec2& ddc);

class CrossingProblem final : public Nlp {
 public:
  // `start` is a validated closed-form plan (planner/plan.hpp) whose degree has free coefficients.
  CrossingProblem(const Robot& robot, const Plan& start, const ProblemSettings& settings);

  int num_variables() const override { return n_; }
  // The solvers see the working set only: rows that are violated or near their bound (see
  // screen() and activate()); every row is still evaluated and checked after each solve.
  int num_constraints() const override { return static_cast<int>(active_.size()); }
  const ConstraintInfo& constraint(int r) const override { return cons_[static_cast<size_t>(active_[static_cast<size_t>(r)])]; }
  int num_rows() const override { return static_cast<int>(cons_.size()); }
  int global_row(int r) const override { return active_[static_cast<size_t>(r)]; }  // working-set row -> row()
  const ConstraintInfo& row(int r) const { return cons_[static_cast<size_t>(r)]; }
  // Working set at x: rows whose slack is below `fraction` of their scale (torque limit, min sin²,
  // 0.05 for the crossing sign, the motion limit), plus, for the time objective, the torque,
  // velocity, acceleration and speed rows within `fraction` of the largest of their kind relative
  // to its limit (they all tighten together as t_f shrinks: τ, q̈ ∝ 1/t_f², q̇, ẋ ∝ 1/t_f).
  void screen(const double* x, double fraction = 0.3);
  // The feedforward model (full eq. 15 / reduced eq. 16) of each grid point is frozen during a
  // solve so that the objective and rows are smooth in x; this sets every point's model from x as
  // sample_at would, and returns true if any changed (the caller then re-solves).
  bool update_models(const double* x);
  // Adds every row violated at x or within `fraction` of its bound; true if the set grew.
  bool activate(const double* x, double fraction = 0.05);
  int num_free() const { return k_; }
  // The start's c_pᵀ Q c_p, in the units where a unit step of z is a unit of Nᵀ Q N.
  double start_energy() const { return energy0_; }
  void bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const override;
  Eigen::VectorXd initial_point();  // z = 0 (the closed form), t_f, p = its grid peak

  // All quantities at x; the result is cached until x changes. False if an evaluation is not finite.
  bool objective(const double* x, double& f) override;
  bool gradient(const double* x, double* g) override;
  bool constraints(const double* x, double* g) override;
  // Dense row-major m × n Jacobian of the working set.
  bool jacobian(const double* x, double* jac) override;
  // Exact Hessian of the Lagrangian obj_factor f + Σ λ_r g_r (r over the working set), dense lower
  // triangle row by row (n(n+1)/2 values), by forward second-order differentiation through the
  // model (problems/second_order.hpp).
  bool hessian(const double* x, double obj_factor, const double* lambda, double* lower) override;

  // The trajectory of x as a CrossingPolynomial in real time (ts, tscale, tf scaled from the start).
  CrossingPolynomial polynomial(const double* x) const;
  // The crossing point at x (the start's, unless the locus angle is a variable).
  Vec2 singular_point(const double* x) const;
  double duration(const double* x) const;
  // Largest violation of g_l ≤ g ≤ g_u over all rows at x (in the constraint's units) and which
  // row (index into row()), -1 if none.
  double max_violation(const double* x, int& row);
  // True if x breaks a motion-limit row (docs/limits.md), or cannot be evaluated.
  bool breaks_motion_limit(const double* x);
  // Grid time of a row (index into row()) at x (s).
  double time_of(const double* x, int row) const;
  std::string describe(const double* x, int row);

  const ProblemSettings& settings() const { return settings_; }
  // Typical objective size (the objective at initial_point()); the adapters divide by it.
  double objective_scale() const override { return objective_scale_; }
  // Largest violation of the working-set rows at x (their units).
  double working_set_violation(const double* x) override;
  void set_torque_limit(double limit);
  void set_min_sin2(double s);
  // New grid motion limits: the same limits finite as at construction (rows are not added), and
  // each range with the middle it had (tightening narrows it symmetrically).
  void set_limits(const Limits& limits);

 private:
  bool evaluate(const double* x, bool derivatives = true);

  Robot robot_;
  ProblemSettings settings_;
  Plan start_;
  int k_ = 0, n_ = 0, nc_ = 0;  // free coefficients, variables, coefficients per axis
  double energy0_ = 0.0;
  int itf_ = -1, ip_ = -1, iq_ = -1;  // index of t_f, p and the locus angle q1 in x, -1 when absent
  Eigen::MatrixXd unit_;         // 2 nc × 2: coefficients for a unit move of the crossing point
  Vec2 xs0_ = Vec2::Zero();
  std::vector<Eigen::Matrix<double, 6, 2>> gu_;  // per point: w-derivatives per unit move of x_s
  // Per point: s = base + G z (+ Gu (x_s(q1) - x_s0)); gq, gqq: ds/dq1, d²s/dq1² (w-derivatives).
  bool point_s(int i, const double* x, Eigen::Matrix<double, 6, 1>& s, Eigen::Matrix<double, 6, 1>& gq,
               Eigen::Matrix<double, 6, 1>& gqq) const;
  Eigen::VectorXd cp_;           // particular solution, [cx; cy]
  Eigen::MatrixXd nullsp_;       // 2 nc × k
  double objective_scale_ = 1.0;
  double tf0_ = 1, ts0_ = 0.5, tscale0_ = 1;
  std::vector<double> w_, weight_;  // grid in w = (t - ts) / T, trapezoid weights summing to 1
  // Per point: position and its w-derivatives at z = 0 (6 values) and their z-gradients (6 × k).
  Eigen::MatrixXd base_;   // N × 6: X, Y, X', Y', X'', Y'' (w-derivatives)
  std::vector<Eigen::MatrixXd> grad_;  // N of 6 × k
  std::vector<int> sign_;   // required assembly sign at each point, 0 where not constrained
  std::vector<char> full_;  // frozen model of each point (1: full eq. 15)
  std::vector<ConstraintInfo> cons_;
  std::vector<int> active_;
  double slack(int r) const;  // distance to the nearer bound, relative to the row's scale (< 0: violated)
  double scale_of(const ConstraintInfo& c) const;  // that scale
  // The outputs of PointOutputs a row may use, in this order (evaluate(), hessian()), and which are.
  enum Output { kTau0, kTau1, kSin0, kSin1, kDet, kQd0, kQd1, kQdd0, kQdd1, kRange0, kRange1, kSpeed2, kOutputs };
  std::vector<int> used_;  // outputs some row uses: the first five, and those of finite limits
  static int output_of(const ConstraintInfo& c);  // the output a row bounds
  // Cache.
  Eigen::VectorXd xcache_;
  bool cached_ = false, cache_ok_ = false, cache_derivs_ = false;
  double f_ = 0;
  Eigen::VectorXd df_, g_;
  Eigen::MatrixXd jac_;
};

}  // namespace fivebar::problems
