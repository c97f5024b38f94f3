#include <fivebar/sim/plant.hpp>

#include <fivebar/model/dynamics.hpp>

namespace fivebar {

Plant::Plant(const Robot& truth, double friction_smoothing) : r_(truth), smoothing_(friction_smoothing) {}

PlantEval Plant::evaluate(const PlantState& s, const Vec2& tau) const {
  const IkmResult ik = inverse_kinematics_elbows(r_.geometry, r_.working_mode, s.x);
  if (!ik.ok()) return PlantEval{};
  return evaluate(ik.pose, s.v, tau);
}

PlantEval Plant::evaluate(const Pose& pose, const Vec2& v, const Vec2& tau) const {
  PlantEval e;
  e.ok = true;
  e.pose = pose;
  const PlantState s{pose.c, v};
  const Mat2 a = matrix_a(e.pose);
  const Vec2 b = matrix_b(r_.geometry, e.pose);
  const Mat2 k = matrix_k(a, b);  // regular at Type 2
  e.qd = k * s.v;
  const Mat2 k_dot = matrix_k_dot(b, matrix_a_dot(r_.geometry, e.pose, s.v, e.qd),
                                  matrix_b_dot(r_.geometry, e.pose, s.v, e.qd), k);
  e.acc = forward_dynamics_task(r_.dynamics, k, k_dot, s.v, tau, smoothing_);
  return e;
}

bool Plant::step(PlantState& s, const Vec2& tau, double h, const Pose* pose) const {
  const PlantEval k1 = pose ? evaluate(*pose, s.v, tau) : evaluate(s, tau);
  if (!k1.ok) return false;
  const PlantEval k2 = evaluate({s.x + 0.5 * h * s.v, s.v + 0.5 * h * k1.acc}, tau);
  if (!k2.ok) return false;
  const Vec2 v2 = s.v + 0.5 * h * k1.acc;
  const PlantEval k3 = evaluate({s.x + 0.5 * h * v2, s.v + 0.5 * h * k2.acc}, tau);
  if (!k3.ok) return false;
  const Vec2 v3 = s.v + 0.5 * h * k2.acc;
  const PlantEval k4 = evaluate({s.x + h * v3, s.v + h * k3.acc}, tau);
  if (!k4.ok) return false;
  const Vec2 v4 = s.v + h * k3.acc;
  s.x += h / 6.0 * (s.v + 2.0 * v2 + 2.0 * v3 + v4);
  s.v += h / 6.0 * (k1.acc + 2.0 * k2.acc + 2.0 * k3.acc + k4.acc);
  return true;
}

}  // namespace fivebar
