#include <fivebar/planner/plan.hpp>

#include <cmath>
#include <string>

#include <fivebar/model/singularity.hpp>
#include <fivebar/planner/format.hpp>

namespace fivebar {
namespace {

using Refusal = Result<void, PlanFailure>;

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

CrossingConditions conditions_of(const PlanRequest& rq) {
  CrossingConditions cc;
  cc.start = rq.start;
  cc.singular = rq.singular;
  cc.end = rq.end;
  cc.ts = rq.t_cross;
  cc.tf = rq.duration;
  cc.criterion = rq.criterion;
  cc.vanish = rq.vanish;
  cc.rest_acceleration = rq.rest_acceleration;
  return cc;
}

// The inverse kinematics of the three poses: each reachable in the working mode.
Refusal reach_poses(const Robot& robot, const PlanRequest& rq, IkmResult ik[3]) {
  const char* fields[3] = {"PlanRequest::start", "PlanRequest::singular", "PlanRequest::end"};
  const Vec2 poses[3] = {rq.start, rq.singular, rq.end};
  for (int i = 0; i < 3; ++i) {
    ik[i] = inverse_kinematics(robot.geometry, robot.working_mode, poses[i]);
    if (!ik[i].ok())
      return Refusal::failure(PlanFailure::unreachable, fields[i],
                              reach_message(robot.geometry, robot.working_mode, poses[i], ik[i]));
  }
  return Refusal::success();
}

// The singular point on the Type 2 locus (or snapped onto it) and clear of Type 1 singularities;
// fills the snapped point and t_s (eq. 5) into `out`.
Refusal place_on_locus(const Robot& robot, const PlanOptions& po, Plan& out) {
  const Geometry& g = robot.geometry;
  const WorkingMode mode = robot.working_mode;
  const Vec2 p = out.request.singular;
  const NearestLocusPoint near = nearest_locus_point(g, mode, p);
  if (!near.found)
    return Refusal::failure(PlanFailure::off_locus, "PlanRequest::singular",
                            "working mode " + to_string(mode) + " has no Type 2 locus");
  if (near.distance > po.locus_tolerance) {
    if (!po.snap)
      return Refusal::failure(PlanFailure::off_locus, "PlanRequest::singular",
                              point(p) + " is " + fmt("%.4f", near.distance * 1e3) +
                                  " mm from the Type 2 locus (tolerance " + fmt("%.4g", po.locus_tolerance * 1e3) +
                                  " mm); the nearest locus point is " + fmt("(%.9f, ", near.pose.c.x()) +
                                  fmt("%.9f)", near.pose.c.y()) + "; pass PlanOptions::snap to move there");
    out.request.singular = near.pose.c;
    out.snapped_by = near.distance;
  }
  out.trajectory.crossing.null_direction = null_direction(matrix_a(near.pose));  // t_s (eq. 5) at the locus point
  if (cond_b(g, near.pose) > robot.control.max_cond_b)
    return Refusal::failure(PlanFailure::off_locus, "PlanRequest::singular",
                            point(out.request.singular) +
                                " is a Type 2 point too close to a Type 1 singularity: cond(B) = " +
                                fmt("%.3g", cond_b(g, near.pose)) + " > max_cond_b " +
                                fmt("%g", robot.control.max_cond_b));
  return Refusal::success();
}

// Start and end strictly on opposite sides of the locus.
Refusal opposite_modes(const Robot& robot, const PlanRequest& rq, const IkmResult ik[3], Crossing& c) {
  const Geometry& g = robot.geometry;
  c.start_assembly = assembly_sign(ik[0].pose);
  c.end_assembly = assembly_sign(ik[2].pose);
  const double on_locus = 1e-9 * g.l2 * g.l3;  // |det A| this small: the pose is itself singular
  if (std::abs(det_a(ik[0].pose)) < on_locus)
    return Refusal::failure(PlanFailure::same_assembly_mode, "PlanRequest::start",
                            point(rq.start) + " lies on the Type 2 locus itself");
  if (std::abs(det_a(ik[2].pose)) < on_locus)
    return Refusal::failure(PlanFailure::same_assembly_mode, "PlanRequest::end",
                            point(rq.end) + " lies on the Type 2 locus itself");
  if (c.start_assembly == c.end_assembly)
    return Refusal::failure(PlanFailure::same_assembly_mode, "PlanRequest::end",
                            "start " + point(rq.start) + " and end " + point(rq.end) +
                                " are in the same assembly mode (sign " + std::to_string(c.start_assembly) +
                                "): a crossing needs them on opposite sides of the Type 2 locus");
  return Refusal::success();
}

}  // namespace

Result<void, PlanFailure> validate(const PlanRequest& rq) {
  const std::pair<const char*, Vec2> poses[3] = {
      {"PlanRequest::start", rq.start}, {"PlanRequest::singular", rq.singular}, {"PlanRequest::end", rq.end}};
  for (const auto& [field, p] : poses)
    if (!finite(p)) return Refusal::failure(PlanFailure::bad_input, field, point(p) + " is not a finite pose");
  if (!std::isfinite(rq.duration) || rq.duration <= 0 || rq.duration > 3600)
    return Refusal::failure(PlanFailure::bad_input, "PlanRequest::duration",
                            shortest(rq.duration) + " s" + " must be a time in (0, 3600] s");
  if (!std::isfinite(rq.t_cross) || rq.t_cross <= 0 || rq.t_cross >= rq.duration)
    return Refusal::failure(PlanFailure::bad_input, "PlanRequest::t_cross",
                            shortest(rq.t_cross) + " s" + " must lie strictly between 0 and the duration " +
                                shortest(rq.duration) + " s");
  if (rq.vanish < 0 || rq.vanish > 6)
    return Refusal::failure(PlanFailure::bad_input, "PlanRequest::vanish", std::to_string(rq.vanish) + " must be 0..6");
  const int dmin = default_degree(conditions_of(rq));
  if (rq.degree != 0 && (rq.degree < dmin || rq.degree > kMaxDegree))
    return Refusal::failure(PlanFailure::bad_input, "PlanRequest::degree",
                            std::to_string(rq.degree) + " must be in " + std::to_string(dmin) + ".." +
                                std::to_string(kMaxDegree) + " (at least the " + std::to_string(dmin) +
                                " conditions per axis)");
  return Refusal::success();
}

Result<void, PlanFailure> validate(const PlanOptions& po) {
  if (!valid_grid_rate(po.grid_rate))
    return Refusal::failure(PlanFailure::bad_input, "PlanOptions::grid_rate",
                            fmt("%g Hz", po.grid_rate) + " must be in [10 kHz, 10 MHz]");
  if (!(po.locus_tolerance > 0) || !std::isfinite(po.locus_tolerance))
    return Refusal::failure(PlanFailure::bad_input, "PlanOptions::locus_tolerance",
                            fmt("%g m", po.locus_tolerance) + " must be > 0");
  return Refusal::success();
}

Result<void, PlanFailure> validate(const PlanRequest& rq, const PlanOptions& po) {
  if (Refusal e = validate(rq); !e.ok()) return e;
  if (Refusal e = validate(po); !e.ok()) return e;
  if (!valid_grid_size(po.grid_rate, rq.duration))  // the grid index is an int
    return Refusal::failure(PlanFailure::bad_input, "PlanOptions::grid_rate",
                            fmt("%g Hz", po.grid_rate) + fmt(" over %g s is more than 1e9 grid points", rq.duration));
  return Refusal::success();
}

Result<Plan, PlanFailure> plan(const Robot& robot, const PlanRequest& rq, const PlanOptions& po) {
  using R = Result<Plan, PlanFailure>;
  if (Refusal e = validate(rq, po); !e.ok()) return R::failure(e.error);

  Plan out;
  out.request = rq;
  out.options = po;
  out.trajectory.mode = robot.working_mode;
  out.trajectory.crossing.time = rq.t_cross;
  IkmResult ik[3];
  if (Refusal e = reach_poses(robot, rq, ik); !e.ok()) return R::failure(e.error);
  if (Refusal e = place_on_locus(robot, po, out); !e.ok()) return R::failure(e.error);
  if (Refusal e = opposite_modes(robot, rq, ik, out.trajectory.crossing); !e.ok()) return R::failure(e.error);

  CrossingConditions cc = conditions_of(out.request);
  cc.null_direction = out.trajectory.crossing.null_direction;
  out.request.degree = rq.degree == 0 ? default_degree(cc) : rq.degree;
  Result<CrossingPolynomial, PlanFailure> poly = solve_crossing(cc, out.request.degree);
  if (!poly.ok()) return R::failure(poly.error);
  out.trajectory.poly = poly.value;

  PathCheckOptions co;
  co.grid_rate = po.grid_rate;
  co.torques = true;  // the grid's torque and |q̇| peaks: what the summary reports (issue 33)
  const Result<PathCheck, PlanFailure> ck = check_path(robot, out.trajectory, co);
  out.check = ck.value;
  if (!ck.ok()) {
    R r = R::failure(ck.error);
    r.value = out;  // the refused plan, with what the checker measured and which check failed
    return r;
  }
  return R::success(out);
}

}  // namespace fivebar
