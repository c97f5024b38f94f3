// The planner's per-sample feedforward model (planner/plan.hpp sample_at: IKM, K v, q̈ from the
// derivative of A v = B q̇, full model eq. 15 or reduced eq. 16) written once more over a generic
// scalar, so that Eigen's AutoDiff gives its exact derivatives with respect to (x, v, ẍ). The
// model functions in model/ are double-only; tests/test_problems.cpp checks that this chain
// reproduces sample_at to rounding, so the optimiser and the planner use the same physics.
#pragma once

#include <cmath>

#include <fivebar/model/robot.hpp>

namespace fivebar::problems {

// What the optimiser constrains at one time point.
template <class S>
struct PointOutputs {
  S tau[2];   // feedforward torque (N·m), same model switch as sample_at
  S sin2[2];  // sin² of the elbow angles (Type 1 clearance: cond(B) = 1 / min |sin|)
  S det;      // det A / (l2 l3) = sin of the angle between the distal links (Type 2, assembly sign)
  // Motion limits (Robot::limits, docs/limits.md): q̇ = K v and q̈ = B⁻¹(A ẍ + Ȧ v - Ḃ q̇) as above;
  S qd[2], qdd[2];  // rad/s, rad/s²
  // cos(q_i - m_i) with m_i the middle of joint i's range (1 without a range): smooth, and exact
  // modulo 2π for a width < 2π (|q_i - m_i| ≤ w_i / 2 ⇔ cos(q_i - m_i) ≥ cos(w_i / 2)).
  S range_cos[2];
  S speed2;  // |ẋ|² (m²/s²)
};

// x, v, a: end-effector position (m), velocity (m/s), acceleration (m/s²). `full` selects eq. 15
// (cond(A) ≤ threshold, decided by the caller from the values) or eq. 16. Always defined: the
// elbow square root is clamped like model/kinematics.cpp does, so an iterate slightly outside the
// workspace gives finite numbers (the clearance constraints keep the solution inside).
template <class S>
void point_outputs(const Robot& robot, const S x[2], const S v[2], const S a[2], bool full, PointOutputs<S>& out) {
  using std::sqrt;
  using std::tanh;
  const Geometry& g = robot.geometry;
  const DynamicParams& p = robot.dynamics;
  const double smooth = robot.control.coulomb_smoothing;
  // Elbow of a leg from pivot (px, 0) to C, |elbow - pivot| = lp, |C - elbow| = ld, on side `side`.
  auto elbow = [&](double px, double lp, double ld, int side, S e[2]) {
    const S dx = x[0] - px, dy = x[1];
    const S dist2 = dx * dx + dy * dy;
    const S dist = sqrt(dist2);
    const S along = 0.5 * (lp * lp - ld * ld + dist2) / dist;
    S h2 = lp * lp - along * along;
    if (h2 < 1e-18) h2 = S(1e-18);  // outside the annulus: clamp (finite value and derivative)
    const S h = sqrt(h2);
    const S ux = dx / dist, uy = dy / dist;
    e[0] = px + along * ux - double(side) * h * uy;
    e[1] = along * uy + double(side) * h * ux;
  };
  const double ax_ = -0.5 * g.a, ex_ = 0.5 * g.a;
  S b[2], d[2];
  elbow(ax_, g.l1, g.l2, robot.working_mode.leg1, b);
  elbow(ex_, g.l4, g.l3, robot.working_mode.leg2, d);
  // A rows (C - B), (C - D); b_1 = (B - A) × (C - B), b_2 = (D - E) × (C - D).
  const S a00 = x[0] - b[0], a01 = x[1] - b[1], a10 = x[0] - d[0], a11 = x[1] - d[1];
  const S ab0 = b[0] - ax_, ab1 = b[1], ed0 = d[0] - ex_, ed1 = d[1];
  const S bb0 = ab0 * a01 - ab1 * a00, bb1 = ed0 * a11 - ed1 * a10;
  // q̇ = K v (K = B⁻¹A, regular at Type 2).
  const S qd0 = (a00 * v[0] + a01 * v[1]) / bb0, qd1 = (a10 * v[0] + a11 * v[1]) / bb1;
  // Ȧ rows v - Ḃ, v - Ḋ with Ḃ = q̇1 perp(B - A), Ḋ = q̇2 perp(D - E); Ḃ of the diagonal B.
  const S bdot0 = -qd0 * ab1, bdot1 = qd0 * ab0, ddot0 = -qd1 * ed1, ddot1 = qd1 * ed0;
  const S ad00 = v[0] - bdot0, ad01 = v[1] - bdot1, ad10 = v[0] - ddot0, ad11 = v[1] - ddot1;
  const S bbd0 = (bdot0 * a01 - bdot1 * a00) + (ab0 * ad01 - ab1 * ad00);
  const S bbd1 = (ddot0 * a11 - ddot1 * a10) + (ed0 * ad11 - ed1 * ad10);
  // q̈ = B⁻¹(A ẍ + Ȧ v - Ḃ q̇).
  const S qdd0 = (a00 * a[0] + a01 * a[1] + ad00 * v[0] + ad01 * v[1] - bbd0 * qd0) / bb0;
  const S qdd1 = (a10 * a[0] + a11 * a[1] + ad10 * v[0] + ad11 * v[1] - bbd1 * qd1) / bb1;
  // w_b = Z q̈ + τ_f(q̇) (eq. 20), τ_f = Fv q̇ + Fs tanh(q̇ / smoothing).
  auto sgn = [&](const S& q) { return smooth > 0 ? S(tanh(q / smooth)) : S(q > 0 ? 1.0 : (q < 0 ? -1.0 : 0.0)); };
  out.tau[0] = p.zz1 * qdd0 + p.fv1 * qd0 + p.fs1 * sgn(qd0);
  out.tau[1] = p.zz2 * qdd1 + p.fv2 * qd1 + p.fs2 * sgn(qd1);
  const S det = a00 * a11 - a01 * a10;
  if (full) {
    // τ = w_b + B λ with Aᵀ λ = w_p = m3 ẍ (eq. 1-2, 15).
    const S w0 = p.m3 * a[0], w1 = p.m3 * a[1];
    const S l0 = (a11 * w0 - a10 * w1) / det, l1 = (-a01 * w0 + a00 * w1) / det;
    out.tau[0] += bb0 * l0;
    out.tau[1] += bb1 * l1;
  }
  const double n1 = g.l1 * g.l2, n2 = g.l4 * g.l3;
  out.sin2[0] = bb0 * bb0 / (n1 * n1);
  out.sin2[1] = bb1 * bb1 / (n2 * n2);
  out.det = det / (g.l2 * g.l3);
  out.qd[0] = qd0, out.qd[1] = qd1;
  out.qdd[0] = qdd0, out.qdd[1] = qdd1;
  // (B - A) = l1 (cos q1, sin q1), (D - E) = l4 (cos q2, sin q2): cos(q - m) = (B - A)·(cos m, sin m) / l1.
  const Limits& lim = robot.limits;
  const S* legs[2][2] = {{&ab0, &ab1}, {&ed0, &ed1}};
  const double lp[2] = {g.l1, g.l4};
  for (int j = 0; j < 2; ++j) {
    if (!lim.has_range(j)) {
      out.range_cos[j] = S(1.0);
      continue;
    }
    const double m = 0.5 * (lim.joint_min[j] + lim.joint_max[j]);
    out.range_cos[j] = (*legs[j][0] * (std::cos(m) / lp[j]) + *legs[j][1] * (std::sin(m) / lp[j]));
  }
  out.speed2 = v[0] * v[0] + v[1] * v[1];
}

}  // namespace fivebar::problems
