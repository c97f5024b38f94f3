// The true robot for the simulator: the task-space forward model of README "Simulation" (plant),
//   (m3 I + Kᵀ Z K) v̇ = Kᵀ (τ - τ_f(K v) - Z K̇ v),   K = B⁻¹A,
// which stays regular through Type 2 singularities, integrated by fixed-step RK4 on (x, v).
// The assembly mode is carried by x itself: the plant crosses when det A at IKM(x) changes sign.
#pragma once

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/sim/engine.hpp>

namespace fivebar {

struct PlantState {
  Vec2 x = Vec2::Zero();  // end-effector C (m)
  Vec2 v = Vec2::Zero();  // its velocity (m/s)
};

// Everything the plant computes at one state (no allocation).
struct PlantEval {
  bool ok = false;    // false: C out of reach in the working mode (workspace exit)
  Pose pose;          // elbows b, d and c (q not filled)
  Vec2 qd = Vec2::Zero();
  Vec2 acc = Vec2::Zero();  // v̇
};

class Plant {
 public:
  // friction_smoothing: rad/s, the plant's Coulomb sign(qd) = tanh(qd / this) (0: exact sign).
  Plant(const Robot& truth, double friction_smoothing);
  // v̇ at (x, v) under torque tau.
  PlantEval evaluate(const PlantState& s, const Vec2& tau) const;
  // The same at a closed pose already solved for s.x (its elbows b, d).
  PlantEval evaluate(const Pose& pose, const Vec2& v, const Vec2& tau) const;
  // One RK4 step of length h with tau held constant. False (state untouched) if a stage
  // leaves the workspace. `pose`, when given, is the IKM of s.x (saves one solve).
  bool step(PlantState& s, const Vec2& tau, double h, const Pose* pose = nullptr) const;
  const Robot& robot() const { return r_; }

 private:
  Robot r_;
  double smoothing_;
};

// The Plant above as a PlantEngine: `substeps` RK4 steps per advance(), the assembly mode read
// after each of them.
class NativeEngine final : public PlantEngine {
 public:
  NativeEngine(const Robot& truth, double friction_smoothing, int substeps);
  const char* name() const override { return "native"; }
  bool reset(const Vec2& x) override;
  EngineSample sample() const override { return {pose_, s_.v}; }
  AdvanceResult advance(const Vec2& tau, double dt) override;

 private:
  Plant plant_;
  int substeps_;
  PlantState s_;
  Pose pose_;  // full IKM (q, b, d) of s_.x
  int sign_ = 0;
};

}  // namespace fivebar
