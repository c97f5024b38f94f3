// The polynomial of a crossing trajectory (paper eq. 25, Sec. V-A): per axis x(t) = Σ c_k w^k in
// the well-scaled time w = (t - ts) / T, T = max(ts, tf - ts), so |w| ≤ 1 on [0, tf] and the
// conditions at the crossing involve single coefficients (README "Where the physics and the paper
// disagree"). A value: the planner solves for it, files store it, the simulator evaluates it.
#pragma once

#include <Eigen/Core>

#include <fivebar/model/kinematics.hpp>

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

}  // namespace fivebar
