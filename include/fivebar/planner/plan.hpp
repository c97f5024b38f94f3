// The planner's entry point: plan(robot, request) -> Result<Plan>, then sample(plan) to joint space.
#pragma once

#include <vector>

#include <fivebar/model/robot.hpp>
#include <fivebar/planner/crossing_polynomial.hpp>

namespace fivebar {

struct PlanRequest {
  Vec2 start = Vec2(0.1, 0.3), singular = Vec2(0.0553109645, 0.2), end = Vec2(0.0, 0.1);  // m, the bundled example
  double t_cross = 0.5;   // s
  double duration = 1.0;  // s
  Criterion criterion = Criterion::wp_zero;
  int vanish = 2;          // derivatives of w_p vanishing at ts beyond w_p itself
  int degree = 0;          // 0: default_degree()
  bool rest_acceleration = false;  // also zero acceleration at both ends
  bool snap = false;               // move an off-locus singular point to the nearest locus point
  double locus_tolerance = 1e-6;   // m
  double grid_rate = 10000.0;      // Hz, validation grid (≥ 10 kHz)
};

// What the dense-grid validation measured.
struct PlanCheck {
  int crossings = 0;            // sign changes of det A
  double crossing_time = 0.0;   // s, where the sign changed
  double min_margin = 0.0;      // m, smallest distance inside the reachable annuli
  double max_cond_b = 0.0;      // Type 1 measure
  double time_reduced = 0.0;    // s with cond(A) > threshold (reduced model)
};

struct Plan {
  PlanRequest request;        // as solved (singular point snapped if asked)
  double snapped_by = 0.0;    // m moved by --snap
  WorkingMode mode;
  Vec2 null_direction = Vec2::Zero();  // t_s at the singular point
  int start_assembly = 0, end_assembly = 0;
  CrossingPolynomial poly;
  PlanCheck check;
};

// Validates the request, solves the polynomials, validates them on the dense grid.
Result<Plan> plan(const Robot& robot, const PlanRequest& request);

// One output row (README "CSV columns").
struct Sample {
  double t = 0;
  Vec2 x = Vec2::Zero(), xd = Vec2::Zero(), xdd = Vec2::Zero();
  Vec2 q = Vec2::Zero(), qd = Vec2::Zero(), qdd = Vec2::Zero();
  Vec2 tau = Vec2::Zero();
  double cond_a = 0;
  int model = 1;  // 1 full (eq. 15), 2 reduced (eq. 16)
};

// Joint-space sample and nominal feedforward torque at time t, with the controller's model switch.
// Returns false where the IKM fails (never on a validated plan).
bool sample_at(const Robot& robot, WorkingMode mode, const CrossingPolynomial& poly, double t, Sample& out);

// Samples at k / rate, k = 0, 1, ... plus a last row at tf when tf is not a multiple of 1/rate.
// False if any sample failed (never for a validated plan).
bool sample(const Robot& robot, const Plan& plan, double rate, std::vector<Sample>& out);

}  // namespace fivebar
