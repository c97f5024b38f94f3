// Dense-grid check of an optimised crossing polynomial: the planner's grid checks (reachability,
// Type 1 clearance, exactly one Type 2 crossing at t_s; planner/plan.cpp) plus the feedforward
// torque of sample_at against a limit. planner/plan.hpp only validates its own closed form, so the
// optimiser checks its polynomials here.
#pragma once

#include <string>

#include <fivebar/planner/plan.hpp>

namespace fivebar::problems {

struct GridCheck {
  bool ok = false;              // every check passed
  std::string message;          // first failure (time, pose, reason); empty when ok
  PlanCheck check;              // as the planner reports it
  Vec2 peak_tau = Vec2::Zero(); // max |τ_i| (N·m)
  double peak_time = 0.0;       // s, where the larger of the two peaks is
  double torque_excess = 0.0;   // max |τ_i| - limit (N·m, ≤ 0 when the limit holds)
  double min_sin2 = 1.0;        // smallest sin² of the elbow angles
  double integral_tau2 = 0.0;   // ∫‖τ‖² dt, trapezoid (N²·m²·s)
};

// `reference` supplies the working mode, the assembly signs and the crossing time; `rate` ≥ 10 kHz.
GridCheck check_on_grid(const Robot& robot, const Plan& reference, const CrossingPolynomial& poly, double torque_limit,
                        double rate = 10000.0);

}  // namespace fivebar::problems
