// Crossing polynomials (paper eq. 25, Sec. V-A; NOTES.md): per axis x(t) = Σ c_k w^k with the
// well-scaled time w = (t - ts) / T, T = max(ts, tf - ts), so |w| ≤ 1 on [0, tf] and the
// conditions at the crossing involve single coefficients.
#pragma once

#include <Eigen/Core>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/result.hpp>

namespace fivebar {

constexpr int kMaxDegree = 15;
using Coeffs = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDegree + 1, 1>;

struct CrossingPolynomial {
  double ts = 0.0;     // crossing time (s)
  double tscale = 1.0; // T (s)
  double tf = 0.0;     // duration (s)
  Coeffs cx, cy;       // coefficients of w^0 .. w^degree, in metres
  int degree() const { return static_cast<int>(cx.size()) - 1; }
  // Position, velocity, acceleration at t (Horner; no allocation).
  void evaluate(double t, Vec2& x, Vec2& v, Vec2& a) const;
  // Position only (Horner; no allocation).
  Vec2 position(double t) const {
    const double w = (t - ts) / tscale;
    double px = 0, py = 0;
    for (int k = degree(); k >= 0; --k) px = px * w + cx[k], py = py * w + cy[k];
    return Vec2(px, py);
  }
  // d^order x / dt^order at t.
  Vec2 derivative(double t, int order) const;
};

enum class Criterion {
  wp_zero,     // eq. 14: w_p = 0 and its first N derivatives at ts (ẍ = x⃛ = ... = 0 per axis)
  reciprocal,  // eq. 7-8: t_sᵀ dⁱw_p/dtⁱ = 0, i = 0..N (couples the axes)
};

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
Result<CrossingPolynomial> solve_crossing(const CrossingConditions& c, int degree);

}  // namespace fivebar
