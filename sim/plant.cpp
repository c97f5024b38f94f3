#include <fivebar/sim/plant.hpp>

#include <fivebar/model/dynamics.hpp>

#include <cmath>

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

NativeEngine::NativeEngine(const Robot& truth, double friction_smoothing, int substeps)
    : plant_(truth, friction_smoothing), substeps_(substeps < 1 ? 1 : substeps) {}

bool NativeEngine::reset(const Vec2& x) {
  const IkmResult ik = inverse_kinematics(plant_.robot().geometry, plant_.robot().working_mode, x);
  if (!ik.ok()) return false;
  s_ = PlantState{x, Vec2::Zero()};
  pose_ = ik.pose;
  sign_ = assembly_sign(pose_);
  return true;
}

AdvanceResult NativeEngine::advance(const Vec2& tau, double dt) {
  AdvanceResult r;
  const Robot& t = plant_.robot();
  const double h = dt / substeps_;
  Pose elbows = pose_;
  for (int j = 0; j < substeps_; ++j) {
    if (j > 0) {
      const IkmResult e = inverse_kinematics_elbows(t.geometry, t.working_mode, s_.x);
      if (!e.ok()) return r.ok = false, r.why = "the end-effector left the workspace", r;
      elbows = e.pose;
      // The sign after the last substep is read by sample() at the next sensing instant.
      const int s = assembly_sign(e.pose);
      if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = j * h;
      if (s != 0) sign_ = s;
    }
    if (!plant_.step(s_, tau, h, &elbows) || !std::isfinite(s_.x.x()) || !std::isfinite(s_.x.y()))
      return r.ok = false, r.why = "the end-effector left the workspace", r;
  }
  const IkmResult ik = inverse_kinematics(t.geometry, t.working_mode, s_.x);
  if (!ik.ok()) return r.ok = false, r.why = "the end-effector left the workspace", r;
  pose_ = ik.pose;
  const int s = assembly_sign(pose_);
  if (s != 0 && sign_ != 0 && s != sign_) ++r.sign_changes, r.last_change = dt;
  if (s != 0) sign_ = s;
  return r;
}

}  // namespace fivebar
