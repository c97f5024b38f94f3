// The path checker of README "What the planner checks", in named passes over one grid:
//  1. reach_and_clearance: first point outside the reachable, Type-1-clear band.
//  2. crossings: det A sign changes and cond(A) runs on the points before it (near-grazes).
//  3. extremes: workspace margin and max cond(B), bounded between nodes; or
//  4. torques: sample_at at every point (peak, ∫‖τ‖² dt, limit), which also gives the extremes.
//  5. limits (when the robot has motion limits): the grid's exact peaks of |q̇_i|, |q̈_i|, |ẋ| and
//     of the joint-range excess, by branch and bound between nodes (README "Limits").
//
// Passes 1-3 evaluate the IKM only every kStride points (nodes) and prove what lies between:
//  - Reachability and Type 1 clearance from |C - P|² alone: with θ the angle between proximal and
//    distal link, |C - P|² = lp² + ld² + 2 lp ld cos θ, so sin²θ = 1 - cos²θ; unreachable points
//    have |cos θ| > 1. With ċ = (C - P)·v / (lp ld) and |c̈| ≤ (|v|² + |C - P| |ẍ|) / (lp ld),
//    cos θ is L-Lipschitz on an interval between two nodes, L = max|ċ_node| + max|c̈| h/2.
//  - det A (its sign: the crossings) and cond(A) > threshold ⇔ |det A| < D = (l2² + l3²)/(c + 1/c)
//    (‖A‖_F² = l2² + l3²) need the IKM. d det A/dt = (v - Ḃ)×(C - D) + (C - B)×(v - Ḋ) with
//    |Ḃ| = l1|q̇1| ≤ |v| / sin θ1 (A v = B q̇), so L = |v|max (l3 (1 + 1/sin θ1) + l2 (1 + 1/sin θ2))
//    with the smallest sin θ the cos θ bound allows.
//  - Joint motion (pass 5): with u(q) the proximal and u(φ) the distal link direction of a leg,
//    x = P + lp u(q) + ld u(φ); dotting ẋ, ẍ, x⃛ with u(φ) (or u(q)) gives, with s = sin θ,
//    |q̇| ≤ V = |v|/(lp s), |φ̇| ≤ Φ = |v|/(ld s), |q̈| ≤ Aq = (|ẍ| + lp V² + ld Φ²)/(lp s),
//    |φ̈| ≤ Aφ = (…)/(ld s), |q⃛| ≤ (|x⃛| + 3 lp V Aq + lp V³ + 3 ld Φ Aφ)/(lp s): the Lipschitz
//    constants of q (V), q̇ (Aq) and q̈ (the jerk bound) on an interval.
// An L-Lipschitz f with f_a + f_b > L h at the two nodes of an interval is positive at every point
// of it. Intervals without that proof are evaluated point by point. The extremes are found the
// same way: an interval is refined only if its bound (f_a + f_b + L h)/2 could beat the best value.
#include <fivebar/planner/check.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fivebar/model/dynamics.hpp>
#include <fivebar/planner/format.hpp>

namespace fivebar {

std::optional<PathViolation> parse_path_violation(std::string_view s) {
  for (PathViolation v : {PathViolation::none, PathViolation::workspace, PathViolation::type1, PathViolation::crossing,
                          PathViolation::no_crossing, PathViolation::graze, PathViolation::torque,
                          PathViolation::joint_range, PathViolation::joint_velocity, PathViolation::joint_acceleration,
                          PathViolation::task_speed})
    if (s == to_string(v)) return v;
  return std::nullopt;
}

namespace {

constexpr int kStride = 64;

struct GridNode {
  int i = 0;
  double t = 0;
  Vec2 x = Vec2::Zero(), v = Vec2::Zero();
  double c[2] = {0, 0}, cd[2] = {0, 0}, dist[2] = {0, 0};  // cos θ, its rate, |C - P| per leg
  bool has_pose = false;
  Pose pose;
  double det = 0;
  bool high = false;
};

// Speed bound and the Lipschitz constant of cos θ per leg on an interval between two nodes.
struct Bounds {
  double h, vmax, lc[2];
};

struct Leg {
  Vec2 pivot;
  double mid, inv2, inv1, inner, outer;  // lp² + ld², 1/(2 lp ld), 1/(lp ld), |lp - ld|, lp + ld
  double lp, ld;                         // proximal, distal length
};

// Pass 5's quantities, each maximised over the grid against a bound: |q̇1|, |q̇2|, |q̈1|, |q̈2|,
// |ẋ|, and per joint the excess of the angle over its range (-margin, bound 0).
enum LimitQuantity { kQd1, kQd2, kQdd1, kQdd2, kSpeed, kRange1, kRange2, kQuantities };

struct JointNode {
  GridNode g;
  double f[kQuantities] = {};
  Vec2 x = Vec2::Zero(), v = Vec2::Zero(), acc = Vec2::Zero();
  double dn[kMaxDegree + 1] = {};  // |d^k x/dt^k|, k = 0 .. degree
  Vec2 qd = Vec2::Zero(), qdd = Vec2::Zero();
  Vec2 q = Vec2::Zero(), d = Vec2::Zero();  // where a range is checked: angles, offsets from mid (mod 2π)
};

using Outcome = Result<PathCheck, PlanFailure>;

class PathChecker {
 public:
  PathChecker(const Robot& robot, const Trajectory& traj, const PathCheckOptions& opt)
      : g_(robot.geometry),
        cp_(robot.control),
        robot_(robot),
        traj_(traj),
        poly_(traj.poly),
        mode_(traj.mode),
        opt_(opt),
        n_(std::max(static_cast<int>(std::ceil(poly_.tf * opt.grid_rate)), kMinGridIntervals)),
        dt_(poly_.tf / n_),
        nn_((n_ + kStride - 1) / kStride + 1),
        min_sin2_allowed_(1.0 / (cp_.max_cond_b * cp_.max_cond_b)),
        c_allowed_(std::sqrt(1.0 - min_sin2_allowed_)),
        legs_{{joint_a(g_), g_.l1 * g_.l1 + g_.l2 * g_.l2, 0.5 / (g_.l1 * g_.l2), 1.0 / (g_.l1 * g_.l2),
               std::abs(g_.l1 - g_.l2), g_.l1 + g_.l2, g_.l1, g_.l2},
              {joint_e(g_), g_.l4 * g_.l4 + g_.l3 * g_.l3, 0.5 / (g_.l4 * g_.l3), 1.0 / (g_.l4 * g_.l3),
               std::abs(g_.l4 - g_.l3), g_.l4 + g_.l3, g_.l4, g_.l3}},
        det_bound_((g_.l2 * g_.l2 + g_.l3 * g_.l3) / (cp_.cond_threshold + 1.0 / cp_.cond_threshold)),
        det_eps_(1e-12 * g_.l2 * g_.l3) {
    // max|ẍ| on [0, tf] from the coefficients (|w| ≤ 1 there).
    double amax2 = 0;
    for (int axis = 0; axis < 2; ++axis) {
      const Coeffs& cf = axis == 0 ? poly_.cx : poly_.cy;
      double sum = 0;
      for (int k = 2; k <= poly_.degree(); ++k) sum += k * (k - 1) * std::abs(cf[k]);
      amax2 += sum * sum;
    }
    amax_ = std::sqrt(amax2) / (poly_.tscale * poly_.tscale);
    const Limits& lm = robot.limits;
    const double bound[kQuantities] = {lm.joint_velocity[0], lm.joint_velocity[1], lm.joint_acceleration[0],
                                       lm.joint_acceleration[1], lm.task_speed, 0.0, 0.0};
    // With any limit, every rate quantity is measured exactly (PathCheck reports their peaks).
    for (int k = 0; k < kQuantities; ++k) {
      limit_[k] = bound[k];
      active_[k] = k < kRange1 ? lm.any() : lm.has_range(k - kRange1);
    }
    for (int j = 0; j < 2; ++j) range_half_[j] = lm.range_half(j);
  }

  Outcome run() {
    reach_and_clearance();
    Error<PlanFailure> e = crossings();
    if (e.ok() && first_bad_ >= 0) e = out_of_band();
    if (e.ok() && ck_.crossings != 1) {
      ck_.violation = PathViolation::no_crossing;
      e = fail(fmt("the path does not cross the Type 2 locus at t_s = %g s (it only touches it)", t_cross()));
    }
    if (e.ok() && robot_.limits.any()) e = limits();
    if (!e.ok()) {
      // With torque accounting the figures are still measured over the grid (up to where the path
      // leaves the workspace), so that a refusal reports real peaks, not zeros.
      if (opt_.torques) {
        const PathViolation v = ck_.violation;
        torques();
        ck_.violation = v;
      }
      return failed(e);
    }
    if (opt_.torques) {
      if (Error<PlanFailure> t = torques(); !t.ok()) return failed(t);
    } else {
      extremes();
    }
    return Outcome::success(ck_);
  }

 private:
  double t_cross() const { return traj_.crossing.time; }
  Error<PlanFailure> fail(std::string m) const { return {PlanFailure::validation_failed, "trajectory", std::move(m)}; }
  Outcome failed(const Error<PlanFailure>& e) const {
    Outcome r = Outcome::failure(e);
    r.value = ck_;
    return r;
  }
  int node_index(int j) const { return std::min(j * kStride, n_); }
  double cos_at(const Vec2& x, int l) const {
    return ((x - legs_[l].pivot).squaredNorm() - legs_[l].mid) * legs_[l].inv2;
  }
  double sin2_at(const Vec2& x) const {
    const double c0 = cos_at(x, 0), c1 = cos_at(x, 1);
    return std::min(1.0 - c0 * c0, 1.0 - c1 * c1);
  }
  // Nodes are recomputed by each pass (no storage: a plan may be 3600 s long).
  void make_light(int i, GridNode& nd) const {
    nd.i = i;
    nd.t = i * dt_;
    Vec2 acc;
    poly_.evaluate(nd.t, nd.x, nd.v, acc);
    for (int l = 0; l < 2; ++l) {
      const Vec2 e = nd.x - legs_[l].pivot;
      nd.c[l] = cos_at(nd.x, l);
      nd.cd[l] = e.dot(nd.v) * legs_[l].inv1;
      nd.dist[l] = e.norm();
    }
    nd.has_pose = false;
  }
  void with_pose(GridNode& nd) const {
    if (nd.has_pose) return;
    nd.pose = inverse_kinematics_elbows(g_, mode_, nd.x).pose;  // reachable: pass 1 checked it
    nd.det = det_a(nd.pose);
    nd.high = cond_exceeds(matrix_a(nd.pose), cp_.cond_threshold);
    nd.has_pose = true;
  }
  void make_node(int i, GridNode& nd) const {
    make_light(i, nd);
    with_pose(nd);
  }
  Bounds bounds(const GridNode& a, const GridNode& b) const {
    Bounds bd;
    bd.h = b.t - a.t;
    bd.vmax = std::max(a.v.norm(), b.v.norm()) + amax_ * bd.h / 2;
    for (int l = 0; l < 2; ++l) {
      const double dmax = std::max(a.dist[l], b.dist[l]) + bd.vmax * bd.h / 2;
      const double cdd = (bd.vmax * bd.vmax + dmax * amax_) * legs_[l].inv1;
      bd.lc[l] = std::max(std::abs(a.cd[l]), std::abs(b.cd[l])) + cdd * bd.h / 2;
    }
    return bd;
  }

  // Pass 1: first point outside the reachable, Type-1-clear band; the nodes' extremes of cos θ.
  void reach_and_clearance() {
    GridNode a, b;
    make_light(0, a);
    for (int j = 0; j < nn_; ++j) {
      for (int l = 0; l < 2; ++l) cext_[l][0] = std::max(cext_[l][0], a.c[l]), cext_[l][1] = std::max(cext_[l][1], -a.c[l]);
      if (sin2_at(a.x) < min_sin2_allowed_) {
        first_bad_ = a.i;
        return;
      }
      if (j + 1 == nn_) return;
      make_light(node_index(j + 1), b);
      const Bounds bd = bounds(a, b);
      bool proved = true;
      for (int l = 0; l < 2; ++l)
        proved = proved && (c_allowed_ - std::abs(a.c[l])) + (c_allowed_ - std::abs(b.c[l])) > bd.lc[l] * bd.h + kEps;
      if (!proved)
        for (int i = a.i + 1; i < b.i && first_bad_ < 0; ++i)
          if (sin2_at(poly_.position(i * dt_)) < min_sin2_allowed_) first_bad_ = i;
      if (first_bad_ >= 0) return;
      a = b;
    }
  }

  // The failure of pass 1's first bad point: outside the workspace, or too close to Type 1.
  Error<PlanFailure> out_of_band() {
    const double t = first_bad_ * dt_;
    const Vec2 x = poly_.position(t);
    const IkmResult r = inverse_kinematics_elbows(g_, mode_, x);
    if (!r.ok()) {
      ck_.violation = PathViolation::workspace;
      return fail(fmt("at t = %.4f s the path ", t) + "leaves the workspace: " + reach_message(g_, mode_, x, r));
    }
    ck_.violation = PathViolation::type1;
    return fail(fmt("at t = %.4f s the path ", t) + "reaches " + point(x) +
                fmt(", too close to a Type 1 singularity: cond(B) = %.3g", cond_b(g_, r.pose)) +
                fmt(" > max_cond_b %g", cp_.max_cond_b));
  }

  // Pass 2: det A sign and cond(A) runs on the points before pass 1's first bad point.
  Error<PlanFailure> crossings() {
    const int last = first_bad_ < 0 ? n_ : first_bad_ - 1;
    sign_ = traj_.crossing.start_assembly;
    if (last < 0) return {};
    GridNode a, b;
    make_node(0, a);
    if (Error<PlanFailure> e = visit(a); !e.ok()) return e;
    for (int j = 1; j < nn_ && a.i < last; ++j) {
      make_node(std::min(node_index(j), last), b);  // the grid stops before the pass-1 violation
      if (Error<PlanFailure> e = between(a, b); !e.ok()) return e;
      if (Error<PlanFailure> e = visit(b); !e.ok()) return e;
      a = b;
    }
    return {};
  }

  // The checks of one grid point, in time order.
  Error<PlanFailure> visit(const GridNode& nd) {
    const int i = nd.i;
    const double t = nd.t;
    if (nd.high) ck_.time_reduced += (i == 0 || i == n_) ? dt_ / 2 : dt_;
    // cond(A) above the threshold must be a single interval around ts (the crossing): a run of
    // high cond(A) anywhere else is a near-graze of the locus, where the reduced model would take
    // over without a crossing and with w_p ≠ 0. (A run that crosses is reported as a crossing.)
    if (nd.high && !in_run_) in_run_ = true, run_start_ = i, run_pose_ = nd.x;
    if (in_run_ && (!nd.high || i == n_)) {
      in_run_ = false;
      const double t_end = nd.high ? t : t - dt_;
      if (run_start_ * dt_ - dt_ <= t_cross() && t_cross() <= t_end + dt_ && !ts_run_done_) ts_run_done_ = true;
      else return graze(run_start_ * dt_, t_end);
    }
    const int s = (nd.det > 0) - (nd.det < 0);
    if (s != 0 && s != sign_) {
      ++ck_.crossings;
      ck_.crossing_time = t - dt_ / 2;
      sign_ = s;
      if (ck_.crossings > 1 || std::abs(ck_.crossing_time - t_cross()) > dt_) {
        ck_.violation = PathViolation::crossing;
        return fail(fmt("at t = %.4f s the path ", ck_.crossing_time) + "crosses the Type 2 locus at " + point(nd.x) +
                    " (crossing " + std::to_string(ck_.crossings) + "); " +
                    fmt("the only crossing must be at t_s = %g s", t_cross()));
      }
    }
    return {};
  }

  Error<PlanFailure> graze(double t, double t_end) {
    // The peak of cond(A) over the run, at every grid point of it (only on this failure path).
    double peak = 0, peak_t = t;
    for (int i = run_start_; i * dt_ <= t_end + dt_ / 2; ++i) {
      const double ca = cond(matrix_a(inverse_kinematics_elbows(g_, mode_, poly_.position(i * dt_)).pose));
      if (ca > peak) peak = ca, peak_t = i * dt_;
    }
    ck_.violation = PathViolation::graze;
    return fail(fmt("at t = %.4f s the path ", t) + "comes close to the Type 2 locus at " + point(run_pose_) +
                " without crossing it: cond(A) exceeds cond_threshold " + fmt("%g", cp_.cond_threshold) +
                fmt(" until t = %.4f s", t_end) + fmt(" (peak %.4g", peak) + fmt(" at t = %.4f s)", peak_t) +
                fmt(", away from the crossing at t_s = %g s; it may exceed it only around t_s", t_cross()));
  }

  // What the Lipschitz bound proves for all points between two nodes: 1 all low cond(A) with the
  // nodes' sign, 2 all high cond(A) with the nodes' sign, 0 nothing.
  int det_proved(const GridNode& a, const GridNode& b) const {
    if (!(a.det * b.det > 0)) return 0;
    const Bounds bd = bounds(a, b);
    double lip = 0;
    for (int l = 0; l < 2; ++l) {
      const double cmax = std::max(std::abs(a.c[l]), std::abs(b.c[l])) + bd.lc[l] * bd.h / 2;
      if (!(cmax < 1)) return 0;
      lip += (l == 0 ? g_.l3 : g_.l2) * (1 + 1 / std::sqrt(1 - cmax * cmax));
    }
    const double lh = lip * bd.vmax * bd.h * (1 + 1e-9) + 4 * det_eps_;
    const double da = std::abs(a.det), db = std::abs(b.det);
    if ((da - det_bound_) + (db - det_bound_) > lh) return 1;
    if ((det_bound_ - da) + (det_bound_ - db) > lh && da + db > lh) return 2;
    return 0;
  }

  // Points strictly between a and b (both visited by the caller), in time order: proved intervals
  // at once, the others bisected down to single points.
  Error<PlanFailure> between(const GridNode& a, const GridNode& b) {
    if (b.i - a.i < 2) return {};
    const int proof = det_proved(a, b);
    if (proof == 1) return {};
    if (proof == 2) {  // all high, same sign: the run goes on (a is high)
      for (int i = a.i + 1; i < b.i; ++i) ck_.time_reduced += dt_;
      return {};
    }
    GridNode m;
    make_node((a.i + b.i) / 2, m);
    if (Error<PlanFailure> e = between(a, m); !e.ok()) return e;
    if (Error<PlanFailure> e = visit(m); !e.ok()) return e;
    return between(m, b);
  }

  // Pass 3: extremes of cos θ per leg over the grid (branch and bound on the node intervals):
  // workspace margin min(outer - |C - P|, |C - P| - inner) and max cond(B) = 1 / min sin θ.
  void extremes() {
    GridNode a, b;
    make_light(0, a);
    for (int j = 1; j < nn_; ++j) {
      make_light(node_index(j), b);
      const Bounds bd = bounds(a, b);
      for (int l = 0; l < 2; ++l)
        for (int sg = 0; sg < 2; ++sg) {
          const double f = sg == 0 ? 1.0 : -1.0;
          if (!((f * a.c[l] + f * b.c[l] + bd.lc[l] * bd.h) / 2 > cext_[l][sg] - kEps)) continue;
          for (int i = a.i + 1; i < b.i; ++i) cext_[l][sg] = std::max(cext_[l][sg], f * cos_at(poly_.position(i * dt_), l));
        }
      a = b;
    }
    ck_.min_margin = 1e300;
    double cmax_all = 0;
    for (int l = 0; l < 2; ++l) {
      const double two = 1.0 / legs_[l].inv2;  // 2 lp ld
      ck_.min_margin = std::min({ck_.min_margin, legs_[l].outer - std::sqrt(legs_[l].mid + two * cext_[l][0]),
                                 std::sqrt(legs_[l].mid - two * cext_[l][1]) - legs_[l].inner});
      cmax_all = std::max({cmax_all, cext_[l][0], cext_[l][1]});
    }
    const double min_sin2 = 1.0 - cmax_all * cmax_all;
    ck_.max_cond_b = min_sin2 > 0 ? 1.0 / std::sqrt(min_sin2) : 1e300;
  }

  // Pass 4: the feedforward torque of sample_at at every grid point (peak, ∫‖τ‖² dt by the
  // trapezoid rule), and the extremes read from the same IKM evaluations.
  Error<PlanFailure> torques() {
    const double inv_l12 = 1.0 / (g_.l1 * g_.l2 * g_.l1 * g_.l2), inv_l43 = 1.0 / (g_.l4 * g_.l3 * g_.l4 * g_.l3);
    ck_.min_margin = 1e300;
    double min_sin2 = 1.0;
    Sample s;
    for (int i = 0; i <= n_; ++i) {
      const double t = i * dt_;
      if (!sample_at(robot_, traj_, t, s)) {  // not after pass 1; kept for rounding at the band's edge
        ck_.violation = PathViolation::workspace;
        return fail(fmt("at t = %.4f s the path ", t) + "leaves the workspace at " + point(s.x));
      }
      const IkmResult r = inverse_kinematics_elbows(g_, mode_, s.x);
      ck_.min_margin = std::min(ck_.min_margin, r.margin);
      const Vec2 bd = matrix_b(g_, r.pose);
      min_sin2 = std::min({min_sin2, bd.x() * bd.x() * inv_l12, bd.y() * bd.y() * inv_l43});
      const Vec2 at = s.tau.cwiseAbs();
      if (at.maxCoeff() > ck_.peak_tau.maxCoeff()) ck_.peak_time = t;
      ck_.peak_tau = ck_.peak_tau.cwiseMax(at);
      ck_.peak_qd = ck_.peak_qd.cwiseMax(s.qd.cwiseAbs());  // as pass 5's on the same grid, also without limits
      ck_.integral_tau2 += (i == 0 || i == n_ ? 0.5 : 1.0) * dt_ * s.tau.squaredNorm();
    }
    ck_.max_cond_b = min_sin2 > 0 ? 1.0 / std::sqrt(min_sin2) : 1e300;
    ck_.torque_excess = ck_.peak_tau.maxCoeff() - opt_.torque_limit;
    if (ck_.torque_excess > 0) {
      ck_.violation = PathViolation::torque;
      return fail(fmt("at t = %.4f s the feedforward torque ", ck_.peak_time) + fmt("%.4g N·m", ck_.peak_tau.maxCoeff()) +
                  fmt(" exceeds the torque limit %.4g N·m", opt_.torque_limit));
    }
    return {};
  }

  // Pass 5 (README "Limits"): the grid's exact maxima of |q̇_i|, |q̈_i|, |ẋ| (all of them when any
  // limit is set) and of the range excesses. Nodes first (the best values so far), then each node
  // interval bisected while its bound could beat the best value of a quantity; a violation is the
  // worst quantity relative to its limit.
  // One grid point's quantities; with `bounds`, also what interval_bounds needs.
  void joint_node(int i, JointNode& jn, bool bounds = true) const {
    GridNode& nd = jn.g;
    nd.i = i;
    nd.t = i * dt_;
    poly_.evaluate(nd.t, jn.x, jn.v, jn.acc);
    nd.x = jn.x, nd.v = jn.v;
    nd.pose = inverse_kinematics_elbows(g_, mode_, jn.x).pose;  // reachable: pass 1 checked it
    if (bounds) {
      for (int l = 0; l < 2; ++l) {
        const Vec2 e = jn.x - legs_[l].pivot;
        nd.c[l] = cos_at(jn.x, l);
        nd.cd[l] = e.dot(jn.v) * legs_[l].inv1;
        nd.dist[l] = e.norm();
      }
      derivative_norms(nd.t, jn.dn);
    }
    const JointMotion jm = joint_motion(g_, nd.pose, jn.v, jn.acc);
    jn.qd = jm.qd, jn.qdd = jm.qdd;
    jn.f[kQd1] = std::abs(jm.qd.x()), jn.f[kQd2] = std::abs(jm.qd.y());
    jn.f[kQdd1] = std::abs(jm.qdd.x()), jn.f[kQdd2] = std::abs(jm.qdd.y());
    jn.f[kSpeed] = jn.v.norm();
    for (int j = 0; j < 2; ++j) {
      if (!active_[kRange1 + j]) continue;
      const Vec2 link = j == 0 ? Vec2(nd.pose.b - joint_a(g_)) : Vec2(nd.pose.d - joint_e(g_));
      jn.q[j] = std::atan2(link.y(), link.x());  // as inverse_kinematics (the elbows pose has no q)
      jn.d[j] = robot_.limits.range_offset(j, jn.q[j]);  // in [-π, π]
      jn.f[kRange1 + j] = std::abs(jn.d[j]) - range_half_[j];
    }
  }
  void take(const JointNode& jn) {
    for (int k = 0; k < kQuantities; ++k)
      if (jn.f[k] > best_[k]) best_[k] = jn.f[k], best_i_[k] = jn.g.i;
  }
  // |d^k x/dt^k| at t for k = 0 .. degree: the Taylor shift of the coefficients to w(t).
  void derivative_norms(double t, double out[kMaxDegree + 1]) const {
    const int n = poly_.degree();
    double bx[kMaxDegree + 1], by[kMaxDegree + 1];
    for (int k = 0; k <= n; ++k) bx[k] = poly_.cx[k], by[k] = poly_.cy[k];
    const double w = (t - poly_.ts) / poly_.tscale;
    for (int i = 0; i < n; ++i)
      for (int k = n - 1; k >= i; --k) bx[k] += w * bx[k + 1], by[k] += w * by[k + 1];
    double fact = 1, scale = 1;  // b_k = p⁽ᵏ⁾(w) / k!, d/dt = (1/T) d/dw
    for (int k = 0; k <= n; ++k) {
      out[k] = fact * scale * std::sqrt(bx[k] * bx[k] + by[k] * by[k]);
      fact *= k + 1;
      scale /= poly_.tscale;
    }
  }
  // Upper bounds of the quantities on [a, b]. Every point is within hh = h/2 of a node, so
  // |d^k x/dt^k| ≤ its larger node value + hh times the bound of order k + 1, down from the
  // constant highest derivative; a quantity whose derivative is known at the nodes (|ẋ| by ẍ, q̇
  // by q̈, q by q̇) takes the nearer node's Taylor line plus ½ M hh².
  void interval_bounds(const JointNode& a, const JointNode& b, double ub[kQuantities]) const {
    const double h = b.g.t - a.g.t, hh = h / 2;
    const int n = poly_.degree();
    double bound[kMaxDegree + 2] = {};  // bound[k] ≥ |d^k x/dt^k| on [a, b]; 0 above the degree
    for (int k = n; k >= 0; --k) bound[k] = std::max(a.dn[k], b.dn[k]) + bound[k + 1] * hh;
    const double jl = bound[3], al = bound[2];
    const double vl = std::max(a.v.norm(), b.v.norm()) + al * hh;
    // max over both sides of |y_s ± y'_s hh| and |y_s|: the Taylor line's largest magnitude.
    auto line = [&](double ya, double da, double yb, double db) {
      return std::max({std::abs(ya), std::abs(ya + da * hh), std::abs(yb), std::abs(yb - db * hh)});
    };
    ub[kSpeed] = std::max({a.v.norm(), (a.v + a.acc * hh).norm(), b.v.norm(), (b.v - b.acc * hh).norm()}) +
                 0.5 * jl * hh * hh;
    for (int l = 0; l < 2; ++l) {
      const double dmax = std::max(a.g.dist[l], b.g.dist[l]) + vl * hh;
      const double cdd = (vl * vl + dmax * al) * legs_[l].inv1;
      const double cmax = std::max(std::abs(a.g.c[l]) + std::abs(a.g.cd[l]) * hh, std::abs(b.g.c[l]) + std::abs(b.g.cd[l]) * hh) +
                          0.5 * cdd * hh * hh;
      if (!(cmax < 1)) {
        ub[kQd1 + l] = ub[kQdd1 + l] = ub[kRange1 + l] = kInfinity;
        continue;
      }
      const double s = std::sqrt(1 - cmax * cmax), lp = legs_[l].lp, ld = legs_[l].ld;
      const double vq = vl / (lp * s), vphi = vl / (ld * s);
      const double num = al + lp * vq * vq + ld * vphi * vphi;
      const double aq = num / (lp * s), aphi = num / (ld * s);
      const double jq = (jl + 3 * lp * vq * aq + lp * vq * vq * vq + 3 * ld * vphi * aphi) / (lp * s);
      ub[kQd1 + l] = line(a.qd[l], a.qdd[l], b.qd[l], b.qdd[l]) + 0.5 * jq * hh * hh;
      ub[kQdd1 + l] = (std::abs(a.qdd[l]) + std::abs(b.qdd[l]) + jq * h) / 2;
      ub[kRange1 + l] = std::min(kPi, line(a.d[l], a.qd[l], b.d[l], b.qd[l]) + 0.5 * aq * hh * hh) - range_half_[l];
    }
  }
  void refine(const JointNode& a, const JointNode& b) {
    if (b.g.i - a.g.i < 2) return;
    double ub[kQuantities];
    interval_bounds(a, b, ub);
    bool open = false;
    for (int k = 0; k < kQuantities && !open; ++k)
      open = active_[k] && !(ub[k] + 1e-9 * std::abs(ub[k]) < best_[k] - kEps * (1 + std::abs(best_[k])));
    if (!open) return;
    JointNode m;
    joint_node((a.g.i + b.g.i) / 2, m);
    take(m);
    refine(a, m);
    refine(m, b);
  }
  Error<PlanFailure> limits() {
    for (int k = 0; k < kQuantities; ++k) best_[k] = -kInfinity, best_i_[k] = 0;
    // The nodes are kept for the second sweep up to 8192 of them (a 52 s plan at 10 kHz), else
    // evaluated again (no storage that grows with the duration).
    constexpr int kKeep = 8192;
    std::vector<JointNode> kept;
    if (nn_ <= kKeep) kept.resize(static_cast<size_t>(nn_));
    JointNode a, b;
    for (int j = 0; j < nn_; ++j) {
      JointNode& nd = kept.empty() ? a : kept[static_cast<size_t>(j)];
      joint_node(node_index(j), nd, !kept.empty());
      take(nd);
    }
    auto node = [&](int j, JointNode& out) -> const JointNode& {
      if (!kept.empty()) return kept[static_cast<size_t>(j)];
      joint_node(node_index(j), out);
      return out;
    };
    for (int j = 1; j < nn_; ++j) refine(node(j - 1, a), node(j, b));
    ck_.limits_checked = true;
    ck_.peak_qd = Vec2(best_[kQd1], best_[kQd2]);
    ck_.peak_qdd = Vec2(best_[kQdd1], best_[kQdd2]);
    ck_.peak_speed = best_[kSpeed];
    for (int j = 0; j < 2; ++j) ck_.min_range_margin[j] = active_[kRange1 + j] ? -best_[kRange1 + j] : kInfinity;
    // The worst violation relative to its limit (a range relative to its half width).
    int worst = -1;
    double rel = 0;
    for (int k = 0; k < kQuantities; ++k) {
      if (!active_[k] || !(best_[k] > limit_[k])) continue;
      const double scale = k >= kRange1 ? range_half_[k - kRange1] : limit_[k];
      const double r = (best_[k] - limit_[k]) / scale;
      if (worst < 0 || r > rel) worst = k, rel = r;
    }
    if (worst < 0) return {};
    const int joint = worst == kSpeed ? 0 : (worst - (worst >= kRange1 ? kRange1 : worst >= kQdd1 ? kQdd1 : kQd1));
    const double t = best_i_[worst] * dt_;
    ck_.limit_time = t;
    ck_.limit_joint = joint;
    ck_.limit_value = best_[worst];
    ck_.limit_bound = limit_[worst];
    ck_.limit_excess = best_[worst] - limit_[worst];
    const std::string at = fmt("at t = %.4f s", t), jn = std::to_string(joint + 1);
    const Limits& lm = robot_.limits;
    // The same path, slower: q̇, ẋ scale with 1/t_f and q̈ with 1/t_f² at fixed t_s/t_f; the
    // slowest of every violated rate limit (a joint range does not move with time).
    double slower = 1;
    int violated = 0;
    bool range = false;
    for (int q = 0; q < kQuantities; ++q) {
      if (!active_[q] || !(best_[q] > limit_[q])) continue;
      ++violated;
      if (q >= kRange1) {
        range = true;
        continue;
      }
      const double ratio = best_[q] / limit_[q];
      slower = std::max(slower, q == kQdd1 || q == kQdd2 ? std::sqrt(ratio) : ratio);
    }
    const double k = slower * (1 + 1e-5);  // a little slower, so that the 6 digits printed meet it
    std::string fix;
    if (range)
      fix = violated > 1 ? "; a joint range is broken too, which no duration changes" : "";
    else if (poly_.tf * k > kMaxDuration)
      fix = fmt("; the same path would need t_f = %.6g s, more than the 3600 s a plan may last", poly_.tf * k);
    else
      fix = fmt("; the same path over t_f = %.6g s", poly_.tf * k) + fmt(" (t_s = %.6g s) meets ", poly_.ts * k) +
            (violated > 1 ? "every limit" : "this limit");
    if (worst == kSpeed) {
      ck_.violation = PathViolation::task_speed;
      return fail(at + fmt(" the end-effector speed |v| = %.6g m/s", best_[worst]) +
                  fmt(" exceeds the task-space speed limit %g m/s (limits.task_speed)", lm.task_speed) + fix);
    }
    if (worst >= kRange1) {
      ck_.violation = PathViolation::joint_range;
      JointNode at_node;
      joint_node(best_i_[worst], at_node);
      return fail(at + " joint " + jn + fmt(" is at q%.0f", joint + 1) + fmt(" = %.6g rad", at_node.q[joint]) +
                  fmt(", outside its range [%g, ", lm.joint_min[joint]) + fmt("%g] rad", lm.joint_max[joint]) +
                  fmt(" by %.4g rad (limits.joint_range)", ck_.limit_excess));
    }
    const bool vel = worst < kQdd1;
    ck_.violation = vel ? PathViolation::joint_velocity : PathViolation::joint_acceleration;
    return fail(at + " joint " + jn + (vel ? fmt(" velocity |q%.0fd|", joint + 1) : fmt(" acceleration |q%.0fdd|", joint + 1)) +
                fmt(" = %.6g", best_[worst]) + (vel ? " rad/s" : " rad/s²") + fmt(" exceeds its limit %g", limit_[worst]) +
                (vel ? " rad/s (limits.joint_velocity)" : " rad/s² (limits.joint_acceleration)") + fix);
  }

  static constexpr double kEps = 1e-12;  // margin for the rounding of the evaluated values
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr double kMaxDuration = 3600;  // s, PlanRequest's largest t_f (validate)

  const Geometry& g_;
  const ControlParams& cp_;
  const Robot& robot_;
  const Trajectory& traj_;
  const CrossingPolynomial& poly_;
  const WorkingMode mode_;
  const PathCheckOptions opt_;
  const int n_;
  const double dt_;
  const int nn_;
  const double min_sin2_allowed_, c_allowed_;
  const Leg legs_[2];
  const double det_bound_, det_eps_;
  double amax_ = 0;
  double limit_[kQuantities] = {}, best_[kQuantities] = {};
  int best_i_[kQuantities] = {};
  bool active_[kQuantities] = {};
  double range_half_[2] = {0, 0};
  PathCheck ck_;
  int first_bad_ = -1;
  double cext_[2][2] = {{-2, -2}, {-2, -2}};  // [leg][0: max cos θ, 1: max -cos θ]
  int sign_ = 0;
  bool in_run_ = false, ts_run_done_ = false;
  int run_start_ = 0;
  Vec2 run_pose_ = Vec2::Zero();
};

}  // namespace

bool valid_grid_rate(double hz) { return hz >= kMinGridRate && hz <= kMaxGridRate; }
bool valid_grid_size(double hz, double duration) { return hz * duration <= kMaxGridPoints; }

Result<PathCheck, PlanFailure> check_path(const Robot& robot, const Trajectory& trajectory,
                                          const PathCheckOptions& options) {
  using R = Result<PathCheck, PlanFailure>;
  const CrossingPolynomial& p = trajectory.poly;
  const Crossing& c = trajectory.crossing;
  if (!valid_grid_rate(options.grid_rate))
    return R::failure(PlanFailure::bad_input, "PathCheckOptions::grid_rate",
                      fmt("%g Hz", options.grid_rate) + " must be in [10 kHz, 10 MHz]");
  if (!(p.tf > 0) || !std::isfinite(p.tf) || p.degree() < 0)
    return R::failure(PlanFailure::bad_input, "Trajectory::poly", fmt("t_f = %g s must be a duration > 0", p.tf));
  if (!valid_grid_size(options.grid_rate, p.tf))  // the grid index is an int
    return R::failure(PlanFailure::bad_input, "PathCheckOptions::grid_rate",
                      fmt("%g Hz", options.grid_rate) + fmt(" over %g s is more than 1e9 grid points", p.tf));
  if (!(c.time > 0 && c.time < p.tf) || !(std::abs(c.time - p.ts) <= 1e-12 * p.tf))
    return R::failure(PlanFailure::bad_input, "Trajectory::crossing",
                      fmt("the crossing time %.17g s", c.time) + fmt(" must be the polynomial's t_s = %.17g s", p.ts) +
                          fmt(", inside (0, %g s)", p.tf));
  if (c.start_assembly != 1 && c.start_assembly != -1)
    return R::failure(PlanFailure::bad_input, "Trajectory::crossing",
                      "the start assembly mode " + std::to_string(c.start_assembly) + " must be +1 or -1");
  return PathChecker(robot, trajectory, options).run();
}

}  // namespace fivebar
