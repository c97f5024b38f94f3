// Dynamic model of eq. 19-24 (typos corrected: README "Where the physics and the paper disagree")
// and a task-space forward model that stays regular through Type 2 singularities. No function
// inverts A where it may be singular.
#pragma once

#include <fivebar/model/kinematics.hpp>

namespace fivebar {

// Joint friction τ_f = Fv qd + Fs sgn(qd). sgn(x) = tanh(x / smoothing) when smoothing > 0,
// the exact sign when smoothing == 0.
Vec2 friction(const DynamicParams& p, const Vec2& qd, double smoothing);

// Platform wrench w_p = m3 [ẍ, ÿ] (eq. 20).
inline Vec2 wrench_platform(const DynamicParams& p, const Vec2& acc) { return p.m3 * acc; }
// Leg wrench w_b = Z qdd + τ_f(qd), Z = diag(zz1, zz2) (eq. 20 with accelerations).
Vec2 wrench_legs(const DynamicParams& p, const Vec2& qd, const Vec2& qdd, double smoothing);

// Full inverse model τ = w_b + Jᵀ w_p (eq. 4, 15), computed as τ = w_b + B λ with Aᵀ λ = w_p (eq. 1-2).
// Returns false, leaving tau untouched, when cond(A) > max_cond.
bool inverse_dynamics_full(const DynamicParams& p, const Mat2& a, const Vec2& b, const Vec2& qd,
                           const Vec2& qdd, const Vec2& acc, double smoothing, double max_cond, Vec2& tau);
// The same without the cond(A) check, for a caller that has made it.
Vec2 inverse_dynamics_full(const DynamicParams& p, const Mat2& a, const Vec2& b, const Vec2& qd, const Vec2& qdd,
                           const Vec2& acc, double smoothing);
// Reduced model τ = w_b (eq. 16): never degenerates.
inline Vec2 inverse_dynamics_reduced(const DynamicParams& p, const Vec2& qd, const Vec2& qdd,
                                     double smoothing) {
  return wrench_legs(p, qd, qdd, smoothing);
}

// τ = M qdd + H (eq. 22): M = m3 JᵀJ + Z (eq. 23, zz2), H = m3 Jᵀ J̇ qd + τ_f (eq. 24).
// Needs J and J̇, so only where A is invertible.
void mass_and_bias(const DynamicParams& p, const Mat2& j, const Mat2& j_dot, const Vec2& qd, double smoothing,
                   Mat2& m, Vec2& h);

// Task-space forward model (README "Simulation", plant): (m3 I + Kᵀ Z K) v̇ = Kᵀ (τ - τ_f(K v) - Z K̇ v).
// The mass matrix is ≥ m3 I, so this is finite at and across Type 2 singularities.
Vec2 forward_dynamics_task(const DynamicParams& p, const Mat2& k, const Mat2& k_dot, const Vec2& v,
                           const Vec2& tau, double smoothing);

// Kinetic energy ½ m3 |v|² + ½ qdᵀ Z qd.
double kinetic_energy(const DynamicParams& p, const Vec2& v, const Vec2& qd);

}  // namespace fivebar
