#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/segment.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <fivebar/model/random.hpp>
#include <fivebar/model/singularity.hpp>

namespace fivebar {

namespace {

// Signed det A along start -> end (s in [0, 1]); false where the segment leaves the workspace.
bool det_on_segment(const Robot& r, const Vec2& a, const Vec2& b, double s, double& det) {
  const IkmResult ik = inverse_kinematics_elbows(r.geometry, r.working_mode, a + s * (b - a));
  if (!ik.ok()) return false;
  det = det_a(ik.pose);
  return true;
}

}  // namespace

SegmentCrossings segment_crossings(const Robot& robot, const Vec2& p0, const Vec2& p1, int scan) {
  SegmentCrossings out;
  double prev = 0;
  std::vector<double> lo;
  if (!det_on_segment(robot, p0, p1, 0.0, prev)) {
    out.inside = false, out.leaves_at = p0;
    return out;
  }
  for (int k = 1; k <= scan; ++k) {
    double d;
    const double sk = static_cast<double>(k) / scan;
    if (!det_on_segment(robot, p0, p1, sk, d)) {
      out.inside = false, out.leaves_at = p0 + sk * (p1 - p0);
      return out;
    }
    if ((d > 0) != (prev > 0)) lo.push_back(static_cast<double>(k - 1) / scan);
    prev = d;
  }
  for (double s_lo : lo) {
    double s_hi = s_lo + 1.0 / scan, d_lo;
    det_on_segment(robot, p0, p1, s_lo, d_lo);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (s_lo + s_hi);
      double d;
      det_on_segment(robot, p0, p1, mid, d);
      if ((d > 0) == (d_lo > 0)) s_lo = mid, d_lo = d;
      else s_hi = mid;
    }
    const double s = 0.5 * (s_lo + s_hi);
    const NearestLocusPoint near = nearest_locus_point(robot.geometry, robot.working_mode, p0 + s * (p1 - p0));
    if (!near.found) continue;
    out.s.push_back(s);
    out.points.push_back(near.pose.c);
  }
  return out;
}

namespace {
std::string pair_text(const Vec2& v, int digits) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.*g, %.*g)", digits, v.x(), digits, v.y());
  return buf;
}
}  // namespace

Result<Vec2, PlanFailure> segment_crossing_point(const Robot& robot, const Vec2& start, const Vec2& end, double* fraction) {
  using R = Result<Vec2, PlanFailure>;
  const SegmentCrossings sc = segment_crossings(robot, start, end);
  const std::string seg = "not given, and the straight segment " + pair_text(start, 6) + " -> " + pair_text(end, 6);
  auto refuse = [](const std::string& m) { return R::failure(PlanFailure::bad_input, "PlanRequest::singular", m); };
  if (!sc.inside)
    return refuse(seg + " leaves the workspace of working mode " + to_string(robot.working_mode) + " at " +
                  pair_text(sc.leaves_at, 6) + "; give the crossing point on the locus");
  std::string at;
  for (const Vec2& p : sc.points) at += (at.empty() ? "" : ", ") + pair_text(p, 9);
  if (sc.points.empty())
    return refuse(seg + " does not meet the Type 2 locus: start and end are in the same assembly mode (a crossing joins "
                        "opposite ones)");
  if (sc.points.size() % 2 == 0)
    return refuse(seg + " meets the Type 2 locus " + std::to_string(sc.points.size()) + " times (at " + at +
                  "): start and end are in the same assembly mode (a crossing joins opposite ones)");
  if (sc.points.size() > 1)
    return refuse(seg + " meets the Type 2 locus " + std::to_string(sc.points.size()) + " times: at " + at +
                  "; choose one as the crossing point");
  if (fraction) *fraction = sc.s[0];
  return R::success(sc.points[0]);
}

std::optional<PlanRequest> generate_problem(const Robot& robot, std::uint64_t seed, long index,
                                           const GenerateOptions& o) {
  const Geometry& g = robot.geometry;
  const double reach = std::max(g.l1 + g.l2, g.l4 + g.l3);
  Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(index));
  for (long attempt = 0; attempt < o.max_attempts_per_problem; ++attempt) {
    // Poses above the actuated joints (y > 0), as on the prototype.
    const Vec2 p0(rng.uniform(-reach, reach), rng.uniform(0.0, reach));
    const Vec2 p1(rng.uniform(-reach, reach), rng.uniform(0.0, reach));
    const double tf = rng.uniform(o.min_duration, o.max_duration);
    const IkmResult i0 = inverse_kinematics_elbows(g, robot.working_mode, p0);
    const IkmResult i1 = inverse_kinematics_elbows(g, robot.working_mode, p1);
    if (!i0.ok() || !i1.ok() || i0.margin < o.min_margin || i1.margin < o.min_margin) continue;
    if (assembly_sign(i0.pose) * assembly_sign(i1.pose) != -1) continue;
    const double thr = robot.control.cond_threshold;
    if (cond_exceeds(matrix_a(i0.pose), thr) || cond_exceeds(matrix_a(i1.pose), thr)) continue;
    // Exactly one sign change of det A on a fine scan of the segment.
    const SegmentCrossings sc = segment_crossings(robot, p0, p1, 256);
    if (!sc.inside || sc.s.size() != 1) continue;
    const double s = sc.s[0];
    PlanRequest rq;
    rq.start = p0;
    rq.end = p1;
    rq.singular = sc.points[0];
    rq.duration = tf;
    rq.t_cross = tf * std::clamp(s, 0.35, 0.65);  // the crossing time follows the distance, kept central
    const Result<Plan, PlanFailure> p = plan(robot, rq);
    if (!p.ok() || p.value.check.time_reduced > o.max_time_reduced) continue;
    if (o.within_torque_limit) {
      std::vector<Sample> samples;
      if (!sample(robot, p.value.trajectory, robot.control.control_rate, samples)) continue;
      double peak = 0;
      for (const Sample& x : samples) peak = std::max(peak, x.tau.cwiseAbs().maxCoeff());
      if (peak > robot.control.torque_limit) continue;
    }
    return p.value.request;
  }
  return std::nullopt;
}

std::vector<PlanRequest> generate_problems(const Robot& robot, long n, std::uint64_t seed, const GenerateOptions& o) {
  std::vector<PlanRequest> out;
  out.reserve(static_cast<size_t>(std::max(0L, n)));
  for (long i = 0; i < n; ++i) {
    if (std::optional<PlanRequest> rq = generate_problem(robot, seed, i, o)) out.push_back(*rq);
  }
  return out;
}

}  // namespace fivebar
