// The true robot for the simulator: the task-space forward model of README "Simulation" (plant),
//   (m3 I + Kᵀ Z K) v̇ = Kᵀ (τ - τ_f - Z K̇ v),   K = B⁻¹A,
// which stays regular through Type 2 singularities, integrated by RK4 on (x, v). With an exact
// friction model (friction.hpp) the joints stick and slip: a hybrid system whose mode switches
// (a slipping joint stops, a stuck one breaks away) are located in time by bisection, so that
// the steps between them integrate smooth dynamics (README "Friction and the integration step").
// The assembly mode is carried by x itself: the plant crosses when det A at IKM(x) changes sign.
#pragma once

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/sim/engine.hpp>
#include <fivebar/sim/friction.hpp>

namespace fivebar {

struct PlantState {
  Vec2 x = Vec2::Zero();  // end-effector C (m)
  Vec2 v = Vec2::Zero();  // its velocity (m/s)
  // Exact friction models only: per joint 0 stuck (q̇ = 0, held by static friction), ±1 slipping
  // that way. A plant at rest starts stuck.
  int slip[2] = {0, 0};
};

// Everything the plant computes at one state (no allocation).
struct PlantEval {
  bool ok = false;    // false: C out of reach in the working mode (workspace exit)
  Pose pose;          // elbows b, d and c (q not filled)
  Vec2 qd = Vec2::Zero();
  Vec2 acc = Vec2::Zero();   // v̇
  Vec2 held = Vec2::Zero();  // N·m, friction holding each stuck joint (0 where slipping)
  Mat2 k = Mat2::Zero();     // K = B⁻¹A
};

class Plant {
 public:
  // tanh friction: friction_smoothing rad/s, the plant's Coulomb sign(qd) = tanh(qd / this) (0: exact sign).
  Plant(const Robot& truth, double friction_smoothing);
  Plant(const Robot& truth, const PlantFriction& friction);
  // v̇ at s under torque tau.
  PlantEval evaluate(const PlantState& s, const Vec2& tau) const;
  // The same at a closed pose already solved for s.x (its elbows b, d).
  PlantEval evaluate(const Pose& pose, const PlantState& s, const Vec2& tau) const;
  // One RK4 step of length h with tau held constant and the friction modes of s kept. False
  // (state untouched) if a stage leaves the workspace. `pose`, when given, is the IKM of s.x.
  bool step(PlantState& s, const Vec2& tau, double h, const Pose* pose = nullptr) const;
  // h seconds of motion: step() for tanh; for the exact models, RK4 between located mode switches.
  // `switches` (optional) counts them.
  bool advance(PlantState& s, const Vec2& tau, double h, const Pose* pose = nullptr, int* switches = nullptr) const;
  const Robot& robot() const { return r_; }
  const PlantFriction& friction() const { return f_; }

 private:
  bool exact() const { return f_.model != FrictionModel::tanh; }
  // Breakaway of stuck joints whose holding torque exceeds the static level (at e, s's state).
  bool release(PlantState& s, const PlantEval& e) const;
  // A switch happened in (s before, t after): a slipping joint reversed or a stuck one must slip.
  bool switched(const PlantState& t, const PlantEval& e) const;
  Robot r_;
  PlantFriction f_;
};

// The Plant above as a PlantEngine: `substeps` steps per advance(), the assembly mode read after
// each of them.
class NativeEngine final : public PlantEngine {
 public:
  NativeEngine(const Robot& truth, double friction_smoothing, int substeps);
  NativeEngine(const Robot& truth, const PlantFriction& friction, int substeps);
  const char* name() const override { return "native"; }
  bool reset(const Vec2& x) override;
  EngineSample sample() const override { return {pose_, s_.v}; }
  AdvanceResult advance(const Vec2& tau, double dt) override;
  const PlantState& state() const { return s_; }
  long friction_switches() const { return switches_; }

 private:
  Plant plant_;
  int substeps_;
  PlantState s_;
  Pose pose_;  // full IKM (q, b, d) of s_.x
  int sign_ = 0;
  long switches_ = 0;
};

}  // namespace fivebar
