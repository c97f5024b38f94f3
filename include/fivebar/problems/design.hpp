// Building blocks for searches over crossing designs above the optimiser (README "Robust
// crossings"): the usable stretch of the Type 2 locus around a request (as --singular auto uses it),
// the closed form moved along its free coefficients, and a bounded derivative-free minimiser
// (NLopt's BOBYQA, in the solver module that optimize() also loads on first use).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <fivebar/model/result.hpp>
#include <fivebar/model/singularity.hpp>
#include <fivebar/planner/plan.hpp>

namespace fivebar::problems {

// The Type 2 locus branch through the crossing of start -> end (moved onto the locus; failing that,
// the locus point nearest the midpoint) and the range of its proximal angle q1 over which the
// branch exists and keeps cond(B) below 0.9 max_cond_b, at most 0.6 rad either way.
struct LocusRange {
  LocusBranch branch;
  double q1 = 0.0, q1_min = 0.0, q1_max = 0.0;  // rad: the start's, and the bounds
  Vec2 point = Vec2::Zero();                    // m, the locus point at q1
};
// False, with `why`, when the working mode has no locus.
bool locus_range(const Robot& robot, const PlanRequest& request, LocusRange& out, std::string& why);
// The crossing point of `range`'s branch at q1 (false where the branch does not exist).
bool locus_point_at(const Robot& robot, const LocusRange& range, double q1, Vec2& point);

// Free coefficients of the closed form at request.degree: the plan's polynomial c_p + N z with N a
// basis of the crossing conditions' null space scaled so that Nᵀ Q N = I (Q: ∫‖d²x/dw²‖² dw, so a
// unit z moves the acceleration energy by one unit in every direction). The count of z at that
// degree (0 when the degree leaves none), and the closed form's own energy c_pᵀ Q c_p (the scale
// of a useful move: ‖z‖ of its square root changes the path as much as the path itself).
struct FreeCoefficients {
  int count = 0;
  double energy = 0.0;
};
FreeCoefficients free_coefficients(const Robot& robot, const Plan& closed_form);
// The closed form of `request` moved by z (z.size() == free_coefficients(...).count, or empty for
// the closed form itself), checked by the planner's path checker (validation_failed when refused).
Result<Plan, PlanFailure> plan_with_free_coefficients(const Robot& robot, const PlanRequest& request,
                                                      const PlanOptions& options, const std::vector<double>& z);

// Bounded derivative-free minimisation of f over lower ≤ x ≤ upper by NLopt's BOBYQA (Powell's
// quadratic models from interpolation; 2n + 1 points to start). f must be deterministic (common
// random numbers) and finite.
struct BoxMinimizeOptions {
  double max_seconds = 60.0;   // wall time
  int max_evaluations = 1000;
  double x_tolerance = 1e-3;   // absolute, in the units of x
  double initial_step = 0.1;   // initial trust-region radius, in the units of x
};
struct BoxMinimizeResult {
  std::vector<double> x;
  double value = 0.0;
  int evaluations = 0;
  bool converged = false;    // stopped on its tolerance, not on the time or the evaluation count
  bool unavailable = false;  // the solver module could not be loaded (message says why)
  std::string status, message;
};
BoxMinimizeResult minimize_in_box(const std::function<double(const double*)>& f, const std::vector<double>& x0,
                                  const std::vector<double>& lower, const std::vector<double>& upper,
                                  const BoxMinimizeOptions& options = {});

}  // namespace fivebar::problems
