// The crossing conditions of a polynomial (paper eq. 25, Sec. V-A; README "Where the physics and
// the paper disagree") and their solution: boundary positions and velocities, the crossing point at
// t_s, and the criterion at t_s, w_p = 0 with its derivatives (eq. 14) or t_sᵀ·dⁱw_p/dtⁱ = 0
// (eq. 7-8); the free coefficients at minimum ∫‖ẍ‖² dt.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/planner/failure.hpp>
#include <fivebar/trajectory/polynomial.hpp>

namespace fivebar {

enum class Criterion {
  wp_zero,     // eq. 14: w_p = 0 and its first N derivatives at ts (ẍ = x⃛ = ... = 0 per axis)
  reciprocal,  // eq. 7-8: t_sᵀ dⁱw_p/dtⁱ = 0, i = 0..N (couples the axes)
};
// "wp-zero", "reciprocal".
inline const char* to_string(Criterion c) { return c == Criterion::reciprocal ? "reciprocal" : "wp-zero"; }
inline std::optional<Criterion> parse_criterion(std::string_view s) {
  if (s == "wp-zero") return Criterion::wp_zero;
  if (s == "reciprocal") return Criterion::reciprocal;
  return std::nullopt;
}

struct CrossingConditions {
  Vec2 start, singular, end;      // m
  Vec2 start_velocity = Vec2::Zero(), end_velocity = Vec2::Zero();  // m/s
  double ts = 0.5, tf = 1.0;      // s
  Criterion criterion = Criterion::wp_zero;
  int vanish = 2;                 // N: derivatives of w_p that vanish beyond w_p itself
  bool rest_acceleration = false; // also ẍ = 0 at 0 and tf
  Vec2 null_direction = Vec2(1, 0);  // t_s at the singular point (reciprocal criterion)
};

// Number of linear conditions over both axes.
int condition_count(const CrossingConditions& c);
// Smallest degree the criterion needs, with one free coefficient per axis for wp-zero
// (8 for the defaults; 10 with rest_acceleration).
int default_degree(const CrossingConditions& c);

// Linear system E c = r over the stacked coefficients [cx; cy] (rows scaled to unit norm), and the
// Hessian Q of ∫‖ẍ‖² dw over [w(0), w(tf)]. This is what the optimiser's null-space
// parametrisation c = c_p + N z builds on. Conditioning: with σ = min(ts, tf - ts)/T the scaled E
// has condition number ~σ^-(rows at the nearer end + rows at ts - 2), about 1e12 at ts/tf = 1e-3
// with the defaults (intrinsic to conditions clustered at two nearby times, in any fixed basis);
// take c_p from solve_crossing, which solves the cluster separately, rather than from E alone.
using DynMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * (kMaxDegree + 1), 2 * (kMaxDegree + 1)>;
using DynVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * (kMaxDegree + 1), 1>;
struct CrossingSystem {
  double tscale = 1.0;
  DynMatrix e;
  DynVector r;
  DynMatrix q;
};
CrossingSystem crossing_system(const CrossingConditions& c, int degree);

// Solves the conditions with the free coefficients at minimum ∫‖ẍ‖² dt. Fails with ill_posed when
// the conditions are dependent or the minimum is not unique. Per axis (for the reciprocal
// criterion in the frame (t_s, t_s⊥), where it decouples): the conditions at ts fix single
// coefficients exactly; those at the end nearer ts are solved with them as a cluster in σ-scaled
// coefficients, exactly; the far end and the minimum then fix the rest in a well-scaled system.
// Every condition holds to 1e-12 of its own terms (3.5e-14 measured) for ts/tf in [1e-3, 0.999].
Result<CrossingPolynomial, PlanFailure> solve_crossing(const CrossingConditions& c, int degree);

}  // namespace fivebar
