// The planner's entry point, Ruckig-style: plan(robot, request) -> Result<Plan, PlanFailure>, then
// sample(robot, plan.trajectory, rate) to joint space (trajectory/trajectory.hpp).
#pragma once

#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/planner/check.hpp>
#include <fivebar/planner/crossing_polynomial.hpp>
#include <fivebar/planner/failure.hpp>
#include <fivebar/trajectory/trajectory.hpp>

namespace fivebar {

// The problem: where, when and by which criterion to cross. Defaults: the bundled example.
struct PlanRequest {
  Vec2 start = Vec2(0.1, 0.3), singular = Vec2(0.0553109645, 0.2), end = Vec2(0.0, 0.1);  // m, at rest
  double t_cross = 0.5;   // s, t_s
  double duration = 1.0;  // s, t_f
  Criterion criterion = Criterion::wp_zero;
  int vanish = 2;          // derivatives of w_p vanishing at ts beyond w_p itself, 0..6
  int degree = 0;          // 0: default_degree() (one free coefficient per axis), else up to kMaxDegree
  // Zero acceleration at both ends too (README "Trajectory ends"): no torque step when a controller
  // starts or stops. false gives the paper's eq. 25 ends (rest in x and ẋ only, degree 8).
  bool rest_acceleration = true;
};

// The numerical settings, apart from the problem.
struct PlanOptions {
  bool snap = false;              // move an off-locus singular point to the nearest locus point
  double locus_tolerance = 1e-6;  // m, largest accepted distance of the singular point to the locus
  double grid_rate = kMinGridRate;  // Hz, the path checker's grid (≥ 10 kHz, independent of output)
};

struct Plan {
  PlanRequest request;        // as solved (singular point snapped if asked, degree filled in)
  PlanOptions options;
  double snapped_by = 0.0;    // m moved by snap
  Trajectory trajectory;      // polynomial, working mode, crossing (t_s, t_s direction, assembly modes)
  PathCheck check;            // what the path checker measured
};

// The range rules of a request and of the options, each in one place (Ceres' Options::IsValid):
// finite poses, 0 < t_cross < duration ≤ 3600 s, vanish 0..6, degree 0 or up to kMaxDegree,
// locus_tolerance > 0, grid_rate in [10 kHz, 10 MHz]. Kind bad_input, field "PlanRequest::vanish" etc.
Result<void, PlanFailure> validate(const PlanRequest& request);
Result<void, PlanFailure> validate(const PlanOptions& options);
// Both, and the rule that joins them: at most 1e9 grid points over the duration.
Result<void, PlanFailure> validate(const PlanRequest& request, const PlanOptions& options);

// Validates the request and options, checks the poses against the robot (reachable, on the locus,
// opposite assembly modes), solves the polynomials and runs the path checker. When the path
// checker refuses the path (validation_failed), value is the refused plan and value.check says
// which check failed (PathCheck::violation) and what was measured up to it.
Result<Plan, PlanFailure> plan(const Robot& robot, const PlanRequest& request, const PlanOptions& options = {});

}  // namespace fivebar
