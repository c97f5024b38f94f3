#include <fivebar/planner/plan.hpp>

#include "planner/format.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fivebar/model/dynamics.hpp>
#include <fivebar/model/singularity.hpp>

namespace fivebar {
namespace {


// "unreachable" message with the leg and by how much (mm).
std::string reach_message(const Geometry& g, WorkingMode mode, const Vec2& c, const IkmResult& r) {
  const bool leg1 = r.leg == 1;
  const Vec2 pivot = leg1 ? joint_a(g) : joint_e(g);
  const double lp = leg1 ? g.l1 : g.l4, ld = leg1 ? g.l2 : g.l3;
  const char* name = leg1 ? "A" : "E";
  std::string m = point(c) + " is unreachable in working mode " + to_string(mode) + ": |C - " + name + "| = " +
                  fmt("%.5f", (c - pivot).norm()) + " m ";
  if (r.status == Reach::too_far)
    m += "> l" + std::string(leg1 ? "1 + l2" : "4 + l3") + " = " + fmt("%.5f", lp + ld) + " m, ";
  else
    m += "< |l" + std::string(leg1 ? "1 - l2" : "4 - l3") + "| = " + fmt("%.5f", std::abs(lp - ld)) + " m, ";
  m += "out of reach by " + fmt("%.3f", r.violation * 1e3) + " mm (leg " + std::to_string(r.leg) + ")";
  return m;
}

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// The grid check (README "What the planner checks") at every point t_i = i dt of a ≥ 10 kHz grid,
// in time order, first violation reported: what evaluating every point through the IKM finds
// (tests/test_planner.cpp compares with exactly that), at a fraction of the cost.
//  - Reachability and Type 1 clearance from |C - P|² alone: with θ the angle between proximal and
//    distal link, |C - P|² = lp² + ld² + 2 lp ld cos θ, so sin²θ = 1 - cos²θ; unreachable points
//    have |cos θ| > 1. With ċ = (C - P)·v / (lp ld) and |c̈| ≤ (|v|² + |C - P| |ẍ|) / (lp ld),
//    cos θ is L-Lipschitz on an interval between two nodes, L = max|ċ_node| + max|c̈| h/2.
//  - det A (its sign: the crossings) and cond(A) > threshold ⇔ |det A| < D = (l2² + l3²)/(c + 1/c)
//    (‖A‖_F² = l2² + l3²) need the IKM. d det A/dt = (v - Ḃ)×(C - D) + (C - B)×(v - Ḋ) with
//    |Ḃ| = l1|q̇1| ≤ |v| / sin θ1 (A v = B q̇), so L = |v|max (l3 (1 + 1/sin θ1) + l2 (1 + 1/sin θ2))
//    with the smallest sin θ the cos θ bound allows.
// Evaluated through the IKM every kStride points (nodes); an L-Lipschitz f with f_a + f_b > L h
// at the two nodes of an interval is positive at every point of it. Intervals without that
// proof are evaluated point by point. The reported extremes (workspace margin, max cond(B)) are
// found the same way: an interval is refined only if its bound (f_a + f_b + L h)/2 could beat the
// best value found.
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

Error validate(const Robot& robot, Plan& out) {
  const Geometry& g = robot.geometry;
  const WorkingMode mode = out.mode;
  const PlanRequest& rq = out.request;
  const CrossingPolynomial& poly = out.poly;
  const ControlParams& cp = robot.control;
  auto fail = [](std::string m) { return Error{Status::validation_failed, "trajectory", std::move(m)}; };
  const int n = static_cast<int>(std::ceil(rq.duration * rq.grid_rate));
  const double dt = rq.duration / n;
  PlanCheck& ck = out.check;
  const double min_sin2_allowed = 1.0 / (cp.max_cond_b * cp.max_cond_b);
  const double c_allowed = std::sqrt(1.0 - min_sin2_allowed);  // |cos θ| ≤ this
  struct Leg {
    Vec2 pivot;
    double mid, inv2, inv1, inner, outer;  // lp² + ld², 1/(2 lp ld), 1/(lp ld), |lp - ld|, lp + ld
  };
  const Leg legs[2] = {{joint_a(g), g.l1 * g.l1 + g.l2 * g.l2, 0.5 / (g.l1 * g.l2), 1.0 / (g.l1 * g.l2),
                        std::abs(g.l1 - g.l2), g.l1 + g.l2},
                       {joint_e(g), g.l4 * g.l4 + g.l3 * g.l3, 0.5 / (g.l4 * g.l3), 1.0 / (g.l4 * g.l3),
                        std::abs(g.l4 - g.l3), g.l4 + g.l3}};
  auto cos_at = [&](const Vec2& x, int l) { return ((x - legs[l].pivot).squaredNorm() - legs[l].mid) * legs[l].inv2; };
  auto sin2_at = [&](const Vec2& x) {
    const double c0 = cos_at(x, 0), c1 = cos_at(x, 1);
    return std::min(1.0 - c0 * c0, 1.0 - c1 * c1);
  };
  // max|ẍ| on [0, tf] from the coefficients (|w| ≤ 1 there).
  double amax2 = 0;
  for (int axis = 0; axis < 2; ++axis) {
    const Coeffs& cf = axis == 0 ? poly.cx : poly.cy;
    double sum = 0;
    for (int k = 2; k <= poly.degree(); ++k) sum += k * (k - 1) * std::abs(cf[k]);
    amax2 += sum * sum;
  }
  const double amax = std::sqrt(amax2) / (poly.tscale * poly.tscale);

  // Nodes at i = 0, kStride, 2 kStride, ..., n, recomputed by each step (no storage: a plan may be
  // 3600 s long).
  const int nn = (n + kStride - 1) / kStride + 1;
  auto node_index = [&](int j) { return std::min(j * kStride, n); };
  auto make_light = [&](int i, GridNode& nd) {
    nd.i = i;
    nd.t = i * dt;
    Vec2 acc;
    poly.evaluate(nd.t, nd.x, nd.v, acc);
    for (int l = 0; l < 2; ++l) {
      const Vec2 e = nd.x - legs[l].pivot;
      nd.c[l] = cos_at(nd.x, l);
      nd.cd[l] = e.dot(nd.v) * legs[l].inv1;
      nd.dist[l] = e.norm();
    }
    nd.has_pose = false;
  };
  // Bounds on an interval between nodes a and b: speed, and the Lipschitz constant of cos θ per leg.
  struct Bounds {
    double h, vmax, lc[2];
  };
  auto bounds = [&](const GridNode& a, const GridNode& b) {
    Bounds bd;
    bd.h = b.t - a.t;
    bd.vmax = std::max(a.v.norm(), b.v.norm()) + amax * bd.h / 2;
    for (int l = 0; l < 2; ++l) {
      const double dmax = std::max(a.dist[l], b.dist[l]) + bd.vmax * bd.h / 2;
      const double cdd = (bd.vmax * bd.vmax + dmax * amax) * legs[l].inv1;
      bd.lc[l] = std::max(std::abs(a.cd[l]), std::abs(b.cd[l])) + cdd * bd.h / 2;
    }
    return bd;
  };
  const double eps = 1e-12;  // margin for the rounding of the evaluated values

  // 1. First point outside the reachable, Type-1-clear band; the nodes' extremes of cos θ.
  int first_bad = -1;
  double cext[2][2] = {{-2, -2}, {-2, -2}};  // [leg][0: max cos θ, 1: max -cos θ]
  {
    GridNode a, b;
    make_light(0, a);
    for (int j = 0; j < nn; ++j) {
      for (int l = 0; l < 2; ++l) cext[l][0] = std::max(cext[l][0], a.c[l]), cext[l][1] = std::max(cext[l][1], -a.c[l]);
      if (sin2_at(a.x) < min_sin2_allowed) {
        first_bad = a.i;
        break;
      }
      if (j + 1 == nn) break;
      make_light(node_index(j + 1), b);
      const Bounds bd = bounds(a, b);
      bool proved = true;
      for (int l = 0; l < 2; ++l)
        proved = proved && (c_allowed - std::abs(a.c[l])) + (c_allowed - std::abs(b.c[l])) > bd.lc[l] * bd.h + eps;
      if (!proved)
        for (int i = a.i + 1; i < b.i && first_bad < 0; ++i)
          if (sin2_at(poly.position(i * dt)) < min_sin2_allowed) first_bad = i;
      if (first_bad >= 0) break;
      a = b;
    }
  }

  // 2. det A sign and cond(A) runs on the points before it.
  const int last = first_bad < 0 ? n : first_bad - 1;
  int sign = out.start_assembly;
  bool in_run = false, ts_run_done = false;
  int run_start = 0;
  Vec2 run_pose = Vec2::Zero();
  const double det_bound = (g.l2 * g.l2 + g.l3 * g.l3) / (cp.cond_threshold + 1.0 / cp.cond_threshold);
  const double det_eps = 1e-12 * g.l2 * g.l3;
  auto with_pose = [&](GridNode& nd) {
    if (nd.has_pose) return;
    nd.pose = inverse_kinematics_elbows(g, mode, nd.x).pose;  // reachable: step 1 checked it
    nd.det = det_a(nd.pose);
    nd.high = cond_exceeds(matrix_a(nd.pose), cp.cond_threshold);
    nd.has_pose = true;
  };
  auto graze = [&](double t, double t_end) {
    // The peak of cond(A) over the run, at every grid point of it (only on this failure path).
    double peak = 0, peak_t = t;
    for (int i = run_start; i * dt <= t_end + dt / 2; ++i) {
      const double ca = cond(matrix_a(inverse_kinematics_elbows(g, mode, poly.position(i * dt)).pose));
      if (ca > peak) peak = ca, peak_t = i * dt;
    }
    return fail(fmt("at t = %.4f s the path ", t) + "comes close to the Type 2 locus at " + point(run_pose) +
                " without crossing it: cond(A) exceeds cond_threshold " + fmt("%g", cp.cond_threshold) +
                fmt(" until t = %.4f s", t_end) + fmt(" (peak %.4g", peak) + fmt(" at t = %.4f s)", peak_t) +
                fmt(", away from the crossing at t_s = %g s; it may exceed it only around t_s", rq.t_cross));
  };
  // The checks of one grid point, in time order.
  auto visit = [&](int i, const GridNode& nd) -> Error {
    const double t = nd.t;
    if (nd.high) ck.time_reduced += (i == 0 || i == n) ? dt / 2 : dt;
    // cond(A) above the threshold must be a single interval around ts (the crossing): a run of
    // high cond(A) anywhere else is a near-graze of the locus, where the reduced model would take
    // over without a crossing and with w_p ≠ 0. (A run that crosses is reported as a crossing.)
    if (nd.high && !in_run) in_run = true, run_start = i, run_pose = nd.x;
    if (in_run && (!nd.high || i == n)) {
      in_run = false;
      const double t_end = nd.high ? t : t - dt;
      if (run_start * dt - dt <= rq.t_cross && rq.t_cross <= t_end + dt && !ts_run_done) ts_run_done = true;
      else return graze(run_start * dt, t_end);
    }
    const int s = (nd.det > 0) - (nd.det < 0);
    if (s != 0 && s != sign) {
      ++ck.crossings;
      ck.crossing_time = t - dt / 2;
      sign = s;
      if (ck.crossings > 1 || std::abs(ck.crossing_time - rq.t_cross) > dt)
        return fail(fmt("at t = %.4f s the path ", ck.crossing_time) + "crosses the Type 2 locus at " + point(nd.x) +
                    " (crossing " + std::to_string(ck.crossings) + "); " +
                    fmt("the only crossing must be at t_s = %g s", rq.t_cross));
    }
    return Error{};
  };
  // What the Lipschitz bound proves for all points between two nodes: 1 all low cond(A) with the
  // nodes' sign, 2 all high cond(A) with the nodes' sign, 0 nothing.
  auto det_proved = [&](const GridNode& a, const GridNode& b) {
    if (!(a.det * b.det > 0)) return 0;
    const Bounds bd = bounds(a, b);
    double lip = 0;
    for (int l = 0; l < 2; ++l) {
      const double cmax = std::max(std::abs(a.c[l]), std::abs(b.c[l])) + bd.lc[l] * bd.h / 2;
      if (!(cmax < 1)) return 0;
      lip += (l == 0 ? g.l3 : g.l2) * (1 + 1 / std::sqrt(1 - cmax * cmax));
    }
    const double lh = lip * bd.vmax * bd.h * (1 + 1e-9) + 4 * det_eps;
    const double da = std::abs(a.det), db = std::abs(b.det);
    if ((da - det_bound) + (db - det_bound) > lh) return 1;
    if ((det_bound - da) + (det_bound - db) > lh && da + db > lh) return 2;
    return 0;
  };
  auto make_node = [&](int i, GridNode& nd) {
    make_light(i, nd);
    with_pose(nd);
  };
  // Points strictly between a and b (both visited by the caller), in time order: proved intervals
  // at once, the others bisected down to single points.
  auto between = [&](auto& self, const GridNode& a, const GridNode& b) -> Error {
    if (b.i - a.i < 2) return Error{};
    const int proof = det_proved(a, b);
    if (proof == 1) return Error{};
    if (proof == 2) {  // all high, same sign: the run goes on (a is high)
      for (int i = a.i + 1; i < b.i; ++i) ck.time_reduced += dt;
      return Error{};
    }
    GridNode m;
    make_node((a.i + b.i) / 2, m);
    Error e = self(self, a, m);
    if (e.status != Status::ok) return e;
    e = visit(m.i, m);
    if (e.status != Status::ok) return e;
    return self(self, m, b);
  };
  if (last >= 0) {
    GridNode a, b;
    make_node(0, a);
    Error e = visit(0, a);
    if (e.status != Status::ok) return e;
    for (int j = 1; j < nn && a.i < last; ++j) {
      make_node(std::min(node_index(j), last), b);  // the grid stops before the step-1 violation
      e = between(between, a, b);
      if (e.status != Status::ok) return e;
      e = visit(b.i, b);
      if (e.status != Status::ok) return e;
      a = b;
    }
  }
  if (first_bad >= 0) {
    const double t = first_bad * dt;
    const Vec2 x = poly.position(t);
    const IkmResult r = inverse_kinematics_elbows(g, mode, x);
    if (!r.ok()) return fail(fmt("at t = %.4f s the path ", t) + "leaves the workspace: " + reach_message(g, mode, x, r));
    return fail(fmt("at t = %.4f s the path ", t) + "reaches " + point(x) +
                fmt(", too close to a Type 1 singularity: cond(B) = %.3g", cond_b(g, r.pose)) +
                fmt(" > max_cond_b %g", cp.max_cond_b));
  }
  if (ck.crossings != 1)
    return fail(fmt("the path does not cross the Type 2 locus at t_s = %g s (it only touches it)", rq.t_cross));

  // 3. Extremes of cos θ per leg over the grid (branch and bound on the node intervals):
  // workspace margin min(outer - |C - P|, |C - P| - inner) and max cond(B) = 1 / min sin θ.
  {
    GridNode a, b;
    make_light(0, a);
    for (int j = 1; j < nn; ++j) {
      make_light(node_index(j), b);
      const Bounds bd = bounds(a, b);
      for (int l = 0; l < 2; ++l)
        for (int sg = 0; sg < 2; ++sg) {
          const double f = sg == 0 ? 1.0 : -1.0;
          if (!((f * a.c[l] + f * b.c[l] + bd.lc[l] * bd.h) / 2 > cext[l][sg] - eps)) continue;
          for (int i = a.i + 1; i < b.i; ++i) cext[l][sg] = std::max(cext[l][sg], f * cos_at(poly.position(i * dt), l));
        }
      a = b;
    }
  }
  ck.min_margin = 1e300;
  double cmax_all = 0;
  for (int l = 0; l < 2; ++l) {
    const double two = 1.0 / legs[l].inv2;  // 2 lp ld
    ck.min_margin = std::min({ck.min_margin, legs[l].outer - std::sqrt(legs[l].mid + two * cext[l][0]),
                              std::sqrt(legs[l].mid - two * cext[l][1]) - legs[l].inner});
    cmax_all = std::max({cmax_all, cext[l][0], cext[l][1]});
  }
  const double min_sin2 = 1.0 - cmax_all * cmax_all;
  ck.max_cond_b = min_sin2 > 0 ? 1.0 / std::sqrt(min_sin2) : 1e300;
  return Error{};
}

}  // namespace

Result<Plan> plan(const Robot& robot, const PlanRequest& rq) {
  using R = Result<Plan>;
  const Geometry& g = robot.geometry;
  const WorkingMode mode = robot.working_mode;
  // --- request validation ---
  const std::pair<const char*, Vec2> poses[3] = {{"--start", rq.start}, {"--singular", rq.singular}, {"--end", rq.end}};
  for (const auto& [name, p] : poses)
    if (!finite(p)) return R::failure(Status::bad_input, name, point(p) + " is not a finite pose");
  if (!std::isfinite(rq.duration) || rq.duration <= 0 || rq.duration > 3600)
    return R::failure(Status::bad_input, "--duration", fmt("%g s", rq.duration) + " must be a time in (0, 3600] s");
  if (!std::isfinite(rq.t_cross) || rq.t_cross <= 0 || rq.t_cross >= rq.duration)
    return R::failure(Status::bad_input, "--t-cross",
                      fmt("%g s", rq.t_cross) + " must lie strictly between 0 and the duration " +
                          fmt("%g s", rq.duration));
  if (rq.vanish < 0 || rq.vanish > 6)
    return R::failure(Status::bad_input, "--vanish", std::to_string(rq.vanish) + " must be 0..6");
  if (!(rq.grid_rate >= 10000.0) || !(rq.grid_rate <= 1e7))
    return R::failure(Status::bad_input, "grid_rate", fmt("%g Hz", rq.grid_rate) + " must be in [10 kHz, 10 MHz]");
  if (rq.grid_rate * rq.duration > 1e9)  // the grid index is an int
    return R::failure(Status::bad_input, "grid_rate",
                      fmt("%g Hz", rq.grid_rate) + fmt(" over %g s is more than 1e9 grid points", rq.duration));
  if (!(rq.locus_tolerance > 0) || !std::isfinite(rq.locus_tolerance))
    return R::failure(Status::bad_input, "locus_tolerance", fmt("%g m", rq.locus_tolerance) + " must be > 0");

  Plan out;
  out.request = rq;
  out.mode = mode;
  IkmResult ik[3];
  for (int i = 0; i < 3; ++i) {
    ik[i] = inverse_kinematics(g, mode, poses[i].second);
    if (!ik[i].ok()) return R::failure(Status::unreachable, poses[i].first, reach_message(g, mode, poses[i].second, ik[i]));
  }
  const NearestLocusPoint near = nearest_locus_point(g, mode, rq.singular);
  if (!near.found)
    return R::failure(Status::off_locus, "--singular", "working mode " + to_string(mode) + " has no Type 2 locus");
  if (near.distance > rq.locus_tolerance) {
    if (!rq.snap)
      return R::failure(Status::off_locus, "--singular",
                        point(rq.singular) + " is " + fmt("%.4f", near.distance * 1e3) +
                            " mm from the Type 2 locus (tolerance " + fmt("%.4g", rq.locus_tolerance * 1e3) +
                            " mm); the nearest locus point is " + fmt("(%.9f, ", near.pose.c.x()) +
                            fmt("%.9f)", near.pose.c.y()) + "; pass --snap to move there");
    out.request.singular = near.pose.c;
    out.snapped_by = near.distance;
  }
  out.null_direction = null_direction(matrix_a(near.pose));  // t_s (eq. 5) at the locus point
  if (cond_b(g, near.pose) > robot.control.max_cond_b)
    return R::failure(Status::off_locus, "--singular",
                      point(out.request.singular) + " is a Type 2 point too close to a Type 1 singularity: cond(B) = " +
                          fmt("%.3g", cond_b(g, near.pose)) + " > max_cond_b " + fmt("%g", robot.control.max_cond_b));
  out.start_assembly = assembly_sign(ik[0].pose);
  out.end_assembly = assembly_sign(ik[2].pose);
  const double on_locus = 1e-9 * g.l2 * g.l3;  // |det A| this small: the pose is itself singular
  if (std::abs(det_a(ik[0].pose)) < on_locus)
    return R::failure(Status::same_assembly_mode, "--start", point(rq.start) + " lies on the Type 2 locus itself");
  if (std::abs(det_a(ik[2].pose)) < on_locus)
    return R::failure(Status::same_assembly_mode, "--end", point(rq.end) + " lies on the Type 2 locus itself");
  if (out.start_assembly == out.end_assembly)
    return R::failure(Status::same_assembly_mode, "--end",
                      "start " + point(rq.start) + " and end " + point(rq.end) +
                          " are in the same assembly mode (sign " + std::to_string(out.start_assembly) +
                          "): a crossing needs them on opposite sides of the Type 2 locus");

  // --- polynomials ---
  CrossingConditions cc;
  cc.start = rq.start;
  cc.singular = out.request.singular;
  cc.end = rq.end;
  cc.ts = rq.t_cross;
  cc.tf = rq.duration;
  cc.criterion = rq.criterion;
  cc.vanish = rq.vanish;
  cc.rest_acceleration = rq.rest_acceleration;
  cc.null_direction = out.null_direction;
  const int degree = rq.degree == 0 ? default_degree(cc) : rq.degree;
  if (degree < default_degree(cc) || degree > kMaxDegree)
    return R::failure(Status::bad_input, "--degree",
                      std::to_string(degree) + " must be in " + std::to_string(default_degree(cc)) + ".." +
                          std::to_string(kMaxDegree) + " (at least the " + std::to_string(default_degree(cc)) +
                          " conditions per axis)");
  out.request.degree = degree;
  Result<CrossingPolynomial> poly = solve_crossing(cc, degree);
  if (!poly.ok()) return R::failure(poly.error.status, poly.error.input, poly.error.message);
  out.poly = poly.value;

  // --- dense-grid validation ---
  Error e = validate(robot, out);
  if (e.status != Status::ok) return R::failure(e.status, e.input, e.message);
  return R::success(out);
}

bool sample_at(const Robot& robot, WorkingMode mode, const CrossingPolynomial& poly, double t, Sample& s) {
  s.t = t;
  poly.evaluate(t, s.x, s.xd, s.xdd);
  const IkmResult r = inverse_kinematics(robot.geometry, mode, s.x);
  if (!r.ok()) return false;
  s.q = r.pose.q;
  const Mat2 a = matrix_a(r.pose);
  const Vec2 b = matrix_b(robot.geometry, r.pose);
  const JointMotion jm = joint_motion(robot.geometry, r.pose, s.xd, s.xdd);  // through K, never J
  s.qd = jm.qd;
  s.qdd = jm.qdd;
  s.cond_a = cond(a);
  const ControlParams& cp = robot.control;
  // Same switch as the controller: full model (eq. 15) up to the threshold, reduced (eq. 16) above.
  if (inverse_dynamics_full(robot.dynamics, a, b, s.qd, s.qdd, s.xdd, cp.coulomb_smoothing, cp.cond_threshold, s.tau)) {
    s.model = 1;
  } else {
    s.tau = inverse_dynamics_reduced(robot.dynamics, s.qd, s.qdd, cp.coulomb_smoothing);
    s.model = 2;
  }
  return true;
}

bool sample(const Robot& robot, const Plan& plan, double rate, std::vector<Sample>& out) {
  const double tf = plan.poly.tf;
  const long n = static_cast<long>(std::floor(tf * rate + 1e-9));
  out.clear();
  out.reserve(static_cast<size_t>(n) + 2);
  Sample s;
  bool ok = true;
  for (long k = 0; k <= n; ++k) {
    ok &= sample_at(robot, plan.mode, plan.poly, std::min(tf, k / rate), s);
    out.push_back(s);
  }
  if (n / rate < tf - 1e-12) {
    ok &= sample_at(robot, plan.mode, plan.poly, tf, s);
    out.push_back(s);
  }
  return ok;
}

}  // namespace fivebar
