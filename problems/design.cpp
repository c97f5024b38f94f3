// Building blocks of searches over crossing designs (problems/design.hpp, README "Robust crossings").
#include <fivebar/problems/design.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>

#include <fivebar/planner/check.hpp>
#include "problems/crossing_problem.hpp"
#include "problems/solvers.hpp"

namespace fivebar::problems {

bool locus_range(const Robot& robot, const PlanRequest& rq, LocusRange& out, std::string& why) {
  const Geometry& g = robot.geometry;
  const WorkingMode mode = robot.working_mode;
  auto sign_at = [&](const Vec2& p) {
    const IkmResult ik = inverse_kinematics_elbows(g, mode, p);
    return ik.ok() ? assembly_sign(ik.pose) : 0;
  };
  // Where the segment start -> end changes assembly mode (bisected), else its midpoint.
  Vec2 guess = 0.5 * (rq.start + rq.end);
  const int n = 400;
  int prev = sign_at(rq.start);
  for (int k = 1; k <= n; ++k) {
    const Vec2 p = rq.start + (rq.end - rq.start) * (double(k) / n);
    const int sg = sign_at(p);
    if (sg != 0 && prev != 0 && sg != prev) {
      Vec2 a = rq.start + (rq.end - rq.start) * (double(k - 1) / n), b = p;
      for (int it = 0; it < 60; ++it) {
        const Vec2 m = 0.5 * (a + b);
        (sign_at(m) == prev ? a : b) = m;
      }
      guess = 0.5 * (a + b);
      break;
    }
    if (sg != 0) prev = sg;
  }
  const NearestLocusPoint near = nearest_locus_point(g, mode, guess);
  if (!near.found) {
    why = "working mode " + to_string(mode) + " has no Type 2 locus";
    return false;
  }
  const LocusBranch branches[4] = {{false, +1}, {false, -1}, {true, +1}, {true, -1}};
  bool found = false;
  for (const LocusBranch& br : branches) {
    Pose p;
    if (locus_pose(g, mode, br, near.pose.q.x(), p) && (p.c - near.pose.c).norm() < 1e-9) {
      out.branch = br;
      found = true;
      break;
    }
  }
  if (!found) {
    why = "internal error: the locus branch of the starting crossing point was not found";
    return false;
  }
  out.q1 = near.pose.q.x();
  // Bounds of q1: as far as the branch exists and stays clear of Type 1 (cond(B) < 0.9 max_cond_b).
  auto usable = [&](double q1) {
    Pose p;
    Vec2 c, dc, ddc;
    return locus_pose(g, mode, out.branch, q1, p) && cond_b(g, p) < 0.9 * robot.control.max_cond_b &&
           locus_point(g, mode, out.branch, q1, c, dc, ddc);
  };
  const double step = 0.002, reach = 0.6;
  out.q1_min = out.q1_max = out.q1;
  while (out.q1_max - out.q1 < reach && usable(out.q1_max + step)) out.q1_max += step;
  while (out.q1 - out.q1_min < reach && usable(out.q1_min - step)) out.q1_min -= step;
  out.point = near.pose.c;
  return true;
}

bool locus_point_at(const Robot& robot, const LocusRange& range, double q1, Vec2& point) {
  Pose p;
  if (!locus_pose(robot.geometry, robot.working_mode, range.branch, q1, p)) return false;
  point = p.c;
  return true;
}

namespace {
ProblemSettings parametrisation_only() {
  ProblemSettings st;
  st.grid_intervals = 10;  // only the parametrisation is used, not the grid
  return st;
}
}  // namespace

FreeCoefficients free_coefficients(const Robot& robot, const Plan& closed_form) {
  FreeCoefficients f;
  try {
    const CrossingProblem prob(robot, closed_form, parametrisation_only());
    f.count = prob.num_free();
    f.energy = prob.start_energy();
  } catch (const std::invalid_argument&) {
    f.count = 0;  // the degree leaves no free coefficient
  }
  return f;
}

Result<Plan, PlanFailure> plan_with_free_coefficients(const Robot& robot, const PlanRequest& request,
                                                      const PlanOptions& options, const std::vector<double>& z) {
  using R = Result<Plan, PlanFailure>;
  R p0 = plan(robot, request, options);
  if (!p0.ok() || z.empty()) return p0;
  std::optional<CrossingProblem> made;
  try {  // the constructor throws when the degree leaves no free coefficient
    made.emplace(robot, p0.value, parametrisation_only());
  } catch (const std::exception& e) {
    return R::failure(PlanFailure::ill_posed, "z", std::string("the free coefficients cannot be moved: ") + e.what());
  }
  const CrossingProblem& prob = *made;
  if (static_cast<int>(z.size()) != prob.num_free())
    return R::failure(PlanFailure::bad_input, "z",
                      std::to_string(z.size()) + " free coefficients given, the degree has " + std::to_string(prob.num_free()));
  Plan out = p0.value;
  out.trajectory.poly = prob.polynomial(z.data());
  out.trajectory.crossing.time = out.trajectory.poly.ts;
  PathCheckOptions co;
  co.grid_rate = options.grid_rate;
  Result<PathCheck, PlanFailure> c = check_path(robot, out.trajectory, co);
  out.check = c.value;
  if (!c.ok()) {
    R r = R::failure(std::move(c.error));
    r.value = std::move(out);
    return r;
  }
  return R::success(std::move(out));
}

namespace {
struct FunctionBox final : BlackBox {
  const std::function<double(const double*)>& f;
  explicit FunctionBox(const std::function<double(const double*)>& fn) : f(fn) {}
  double value(const double* x) override { return f(x); }
};
}  // namespace

BoxMinimizeResult minimize_in_box(const std::function<double(const double*)>& f, const std::vector<double>& x0,
                                  const std::vector<double>& lower, const std::vector<double>& upper,
                                  const BoxMinimizeOptions& options) {
  FunctionBox box(f);
  BoxSolverOptions o;
  o.max_seconds = options.max_seconds, o.max_evaluations = options.max_evaluations;
  o.x_tolerance = options.x_tolerance, o.initial_step = options.initial_step;
  auto vec = [](const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); };
  const SolveReport rep = solve_box(box, vec(x0), vec(lower), vec(upper), o);
  BoxMinimizeResult r;
  r.x.assign(rep.x.data(), rep.x.data() + rep.x.size());
  if (r.x.empty()) r.x = x0;
  r.value = rep.objective;
  r.evaluations = rep.evaluations;
  r.converged = rep.converged;
  r.unavailable = rep.unavailable;
  r.status = rep.status;
  r.message = rep.message;
  return r;
}

}  // namespace fivebar::problems
