#include <fivebar/planner/chain.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <fivebar/planner/format.hpp>

namespace fivebar {
namespace {

using Refusal = Result<void, PlanFailure>;
using R = Result<ChainPlan, PlanFailure>;

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// "1st", "2nd", ... for the messages.
std::string nth(size_t i) {
  const size_t n = i + 1;
  const char* suffix = (n % 100 >= 11 && n % 100 <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

// The waypoint times T_0 = 0, T_1 ... T_{n-1} (the vias), T_n = duration.
std::vector<double> waypoint_times(const ChainRequest& rq) {
  const size_t n = rq.singular.size();
  std::vector<double> t(n + 1);
  t[0] = 0.0;
  for (size_t k = 1; k < n; ++k)
    t[k] = rq.via_time.empty() ? rq.duration * static_cast<double>(k) / static_cast<double>(n) : rq.via_time[k - 1];
  t[n] = rq.duration;
  return t;
}

Vec2 waypoint(const ChainRequest& rq, size_t k) {
  return k == 0 ? rq.start : k == rq.singular.size() ? rq.end : rq.via[k - 1];
}
// The chain's input that is waypoint k: its field, index and name in messages.
struct Input {
  std::string field, name;
  long index;
};
Input waypoint_input(const ChainRequest& rq, size_t k) {
  if (k == 0) return {"ChainRequest::start", "start", -1};
  if (k == rq.singular.size()) return {"ChainRequest::end", "end", -1};
  return {"ChainRequest::via", "via " + std::to_string(k), static_cast<long>(k - 1)};
}

// "segment 2 of 3 (via 1 (x, y) -> P2 (x, y) -> end (x, y), t = 1 .. 2 s)".
std::string segment_name(const ChainRequest& rq, const std::vector<double>& T, size_t k) {
  const size_t n = rq.singular.size();
  return "segment " + std::to_string(k + 1) + " of " + std::to_string(n) + " (" + waypoint_input(rq, k).name + " " +
         point(waypoint(rq, k)) + " -> crossing point " + std::to_string(k + 1) + " " + point(rq.singular[k]) + " -> " +
         waypoint_input(rq, k + 1).name + " " + point(waypoint(rq, k + 1)) + ", t = " + shortest(T[k]) + " .. " +
         shortest(T[k + 1]) + " s)";
}

// A segment's refusal as the chain's: the planner's field mapped to the chain's input.
Error<PlanFailure> chain_error(const ChainRequest& rq, const std::vector<double>& T, size_t k, const Error<PlanFailure>& e) {
  Error<PlanFailure> out = e;
  out.index = static_cast<long>(k);
  if (e.field == "PlanRequest::start" || e.field == "PlanRequest::end") {
    const Input in = waypoint_input(rq, e.field == "PlanRequest::start" ? k : k + 1);
    out.field = in.field, out.index = in.index;
  } else if (e.field == "PlanRequest::singular") {
    out.field = "ChainRequest::singular";
  } else if (e.field == "PlanRequest::t_cross") {
    out.field = "ChainRequest::t_cross";
  } else if (e.field == "PlanRequest::duration") {
    out.field = rq.via_time.empty() ? "ChainRequest::duration" : "ChainRequest::via_time";
  } else if (e.field.rfind("PlanRequest::", 0) == 0) {
    out.field = "ChainRequest::" + e.field.substr(13);
  }
  std::string m = segment_name(rq, T, k);
  if (e.field == "trajectory") m += " (times from the segment's start)";
  out.message = m + ": " + e.message;
  return out;
}

}  // namespace

std::vector<double> ChainPlan::crossing_times() const {
  std::vector<double> t;
  for (size_t k = 0; k < segments.size(); ++k) t.push_back(t0[k] + segments[k].trajectory.crossing.time);
  return t;
}

int ChainPlan::segment_at(double t) const {
  int k = 0;
  while (k + 1 < static_cast<int>(t0.size()) && t >= t0[static_cast<size_t>(k) + 1]) ++k;
  return k;
}

Result<void, PlanFailure> validate(const ChainRequest& rq) {
  if (!finite(rq.start)) return Refusal::failure(PlanFailure::bad_input, "ChainRequest::start", point(rq.start) + " is not a finite pose");
  if (!finite(rq.end)) return Refusal::failure(PlanFailure::bad_input, "ChainRequest::end", point(rq.end) + " is not a finite pose");
  const size_t n = rq.singular.size();
  if (n == 0) return Refusal::failure(PlanFailure::bad_input, "ChainRequest::singular", "is empty: a chain needs at least one crossing point");
  for (size_t i = 0; i < n; ++i)
    if (!finite(rq.singular[i]))
      return Refusal::failure(PlanFailure::bad_input, "ChainRequest::singular",
                              "the " + nth(i) + " crossing point " + point(rq.singular[i]) + " is not a finite pose", static_cast<long>(i));
  if (rq.via.size() != n - 1)
    return Refusal::failure(PlanFailure::bad_input, "ChainRequest::via",
                            std::to_string(n) + " crossing point(s) need exactly " + std::to_string(n - 1) +
                                " via(s), one between each two crossings; got " + std::to_string(rq.via.size()));
  for (size_t i = 0; i < rq.via.size(); ++i)
    if (!finite(rq.via[i]))
      return Refusal::failure(PlanFailure::bad_input, "ChainRequest::via",
                              "via " + std::to_string(i + 1) + " " + point(rq.via[i]) + " is not a finite pose", static_cast<long>(i));
  if (!std::isfinite(rq.duration) || rq.duration <= 0 || rq.duration > 3600)
    return Refusal::failure(PlanFailure::bad_input, "ChainRequest::duration", shortest(rq.duration) + " s must be a time in (0, 3600] s");
  if (!rq.via_time.empty()) {
    if (rq.via_time.size() != rq.via.size())
      return Refusal::failure(PlanFailure::bad_input, "ChainRequest::via_time",
                              "has " + std::to_string(rq.via_time.size()) + " time(s) for " + std::to_string(rq.via.size()) +
                                  " via(s): give one per via or none (equal segments)");
    double prev = 0;
    for (size_t i = 0; i < rq.via_time.size(); ++i) {
      const double t = rq.via_time[i];
      if (!std::isfinite(t) || t <= prev || t >= rq.duration)
        return Refusal::failure(PlanFailure::bad_input, "ChainRequest::via_time",
                                "via " + std::to_string(i + 1) + " at " + shortest(t) + " s: the via times must increase strictly from 0 (" +
                                    (i == 0 ? std::string("start") : "via " + std::to_string(i) + " at " + shortest(prev) + " s") +
                                    ") and stay below the duration " + shortest(rq.duration) + " s",
                                static_cast<long>(i));
      prev = t;
    }
  }
  if (!rq.t_cross.empty()) {
    if (rq.t_cross.size() != n)
      return Refusal::failure(PlanFailure::bad_input, "ChainRequest::t_cross",
                              "has " + std::to_string(rq.t_cross.size()) + " time(s) for " + std::to_string(n) +
                                  " crossing point(s): give one per crossing or none (each segment's middle)");
    const std::vector<double> T = waypoint_times(rq);
    for (size_t k = 0; k < n; ++k) {
      const double t = rq.t_cross[k];
      if (!std::isfinite(t) || t <= T[k] || t >= T[k + 1])
        return Refusal::failure(PlanFailure::bad_input, "ChainRequest::t_cross",
                                "the " + nth(k) + " crossing time " + shortest(t) + " s lies outside its segment: crossing " +
                                    std::to_string(k + 1) + " must come strictly between " + shortest(T[k]) + " s (" +
                                    waypoint_input(rq, k).name + ") and " + shortest(T[k + 1]) + " s (" +
                                    waypoint_input(rq, k + 1).name + ")",
                                static_cast<long>(k));
    }
  }
  return Refusal::success();
}

std::vector<PlanRequest> segment_requests(const ChainRequest& rq) {
  const std::vector<double> T = waypoint_times(rq);
  std::vector<PlanRequest> out;
  for (size_t k = 0; k < rq.singular.size(); ++k) {
    PlanRequest p;
    p.start = waypoint(rq, k);
    p.singular = rq.singular[k];
    p.end = waypoint(rq, k + 1);
    p.duration = T[k + 1] - T[k];
    p.t_cross = rq.t_cross.empty() ? 0.5 * p.duration : rq.t_cross[k] - T[k];
    p.criterion = rq.criterion;
    p.vanish = rq.vanish;
    p.degree = rq.degree;
    p.rest_acceleration = rq.rest_acceleration;
    out.push_back(p);
  }
  return out;
}

Result<ChainPlan, PlanFailure> plan_chain(const Robot& robot, const ChainRequest& rq, const PlanOptions& po) {
  if (Refusal e = validate(rq); !e.ok()) return R::failure(e.error);
  const Geometry& g = robot.geometry;
  const size_t n = rq.singular.size();
  const std::vector<double> T = waypoint_times(rq);
  ChainPlan out;
  out.tf = rq.duration;
  // Every waypoint reachable, clear of Type 1 (README "What the planner checks": cond(B) ≤
  // max_cond_b on the path) and strictly off the locus, before any segment is solved.
  for (size_t k = 0; k <= n; ++k) {
    const Input in = waypoint_input(rq, k);
    const Vec2 p = waypoint(rq, k);
    const IkmResult ik = inverse_kinematics(g, robot.working_mode, p);
    if (!ik.ok())
      return R::failure(PlanFailure::unreachable, in.field, in.name + ": " + reach_message(g, robot.working_mode, p, ik), in.index);
    if (const double cb = cond_b(g, ik.pose); cb > robot.control.max_cond_b)
      return R::failure(PlanFailure::unreachable, in.field,
                        in.name + " " + point(p) + " is too close to a Type 1 singularity: cond(B) = " + fmt("%.3g", cb) +
                            " > max_cond_b " + fmt("%g", robot.control.max_cond_b) + " (a leg nearly extended or folded)",
                        in.index);
    if (std::abs(det_a(ik.pose)) < 1e-9 * g.l2 * g.l3)  // the planner's test (plan.cpp opposite_modes)
      return R::failure(PlanFailure::same_assembly_mode, in.field,
                        in.name + " " + point(p) + " lies on the Type 2 locus itself: a waypoint must be in one assembly mode",
                        in.index);
    out.assembly.push_back(assembly_sign(ik.pose));
  }
  // Each segment crosses once: consecutive waypoints on opposite sides of the locus.
  std::string sequence;
  for (size_t k = 0; k <= n; ++k)
    sequence += (k ? ", " : "") + waypoint_input(rq, k).name + " " + (out.assembly[k] > 0 ? "+1" : "-1");
  for (size_t k = 0; k < n; ++k)
    if (out.assembly[k] == out.assembly[k + 1]) {
      const Input in = waypoint_input(rq, k + 1);
      return R::failure(PlanFailure::same_assembly_mode, in.field,
                        segment_name(rq, T, k) + ": " + waypoint_input(rq, k).name + " and " + in.name +
                            " are in the same assembly mode (" + std::string(out.assembly[k] > 0 ? "+1" : "-1") +
                            "), so crossing point " + std::to_string(k + 1) +
                            " cannot be crossed once between them; the waypoints must alternate sides of the Type 2 "
                            "locus (" + sequence + ")",
                        in.index);
    }
  const std::vector<PlanRequest> segs = segment_requests(rq);
  for (size_t k = 0; k < n; ++k) {
    Result<Plan, PlanFailure> p = plan(robot, segs[k], po);
    if (!p.ok()) {
      R r = R::failure(chain_error(rq, T, k, p.error));
      if (p.error.kind == PlanFailure::validation_failed) {
        r.value = std::move(out);
        r.value.segments.push_back(std::move(p.value));
        r.value.t0.push_back(T[k]);
      }
      return r;
    }
    out.segments.push_back(std::move(p.value));
    out.t0.push_back(T[k]);
  }
  return R::success(std::move(out));
}

bool sample_chain(const Robot& robot, const ChainPlan& chain, double rate, std::vector<Sample>& out) {
  out.clear();
  if (chain.segments.empty() || !(rate > 0)) return false;
  const double tf = chain.duration();
  const long n = static_cast<long>(std::floor(tf * rate + 1e-9));  // as sample() (trajectory.cpp)
  out.reserve(static_cast<size_t>(n) + 2);
  Sample s;
  bool ok = true;
  auto at = [&](long k, double t) {
    const int i = chain.segment_at(t);
    const Plan& seg = chain.segments[static_cast<size_t>(i)];
    const double local = std::clamp(t - chain.t0[static_cast<size_t>(i)], 0.0, seg.trajectory.duration());
    ok &= sample_at(robot, seg.trajectory, local, s);
    s.k = k;
    s.t = t;
    out.push_back(s);
  };
  for (long k = 0; k <= n; ++k) at(k, std::min(tf, k / rate));
  if (n / rate < tf - 1e-12) at(n + 1, tf);
  return ok;
}

}  // namespace fivebar
