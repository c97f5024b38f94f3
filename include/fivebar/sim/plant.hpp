// The true robot for the simulator: the task-space forward model of README "Simulation" (plant),
//   (m3 I + Kᵀ Z K) v̇ = Kᵀ (τ - τ_f - Z K̇ v),   K = B⁻¹A,
// which stays regular through Type 2 singularities, integrated by RK4 on (x, v). With an exact
// friction model (friction.hpp) the joints stick and slip: a hybrid system whose mode switches
// (a slipping joint stops, a stuck one breaks away) are located in time by bisection, so that
// the steps between them integrate smooth dynamics (docs/simulation.md, "Friction and the
// integration step"). At each switch the two joints' modes are chosen together (select_modes):
// a set of stuck joints is admissible only if the torques holding them lie within their breakaway
// and it costs no kinetic energy at that instant; a joint starting to slip must accelerate the
// way its friction opposes. So velocities are continuous through every switch and friction only
// removes energy at the finite rate τ_f·q̇ (the energy account below proves it on every run).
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
  Vec2 tau_f = Vec2::Zero(); // N·m, the joints' friction torque (resisting; held where stuck)
  Vec2 qdd = Vec2::Zero();   // rad/s², q̈ = K v̇ + K̇ v (exact friction models only; 0 for tanh)
  Mat2 k = Mat2::Zero();     // K = B⁻¹A
};

// Work done on the plant, integrated with the RK4 stages of the motion (J). Friction work is
// the integral of -τ_f·q̇ (never positive) plus the energy of the drift corrections that keep a
// stuck joint's q̇ at zero; `jumps` counts the instants where the kinetic energy changed by more
// than kJumpTolerance (a mode switch must change it by nothing).
struct PlantWork {
  double actuator = 0.0;   // ∫ τ·q̇ dt
  double friction = 0.0;   // ∫ -τ_f·q̇ dt + corrections, ≤ 0
  long jumps = 0;
  double max_jump = 0.0;   // J, the largest |ΔE_k| at one instant
  long guard_hits = 0;     // steps cut short of their switches by kMaxSwitchesPerStep (chatter)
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
  // (state untouched) if a stage leaves the workspace. `pose`, when given, is the IKM of s.x;
  // `work`, when given, receives the step's actuator and friction work (RK4 quadrature).
  bool step(PlantState& s, const Vec2& tau, double h, const Pose* pose = nullptr, PlantWork* work = nullptr) const;
  // h seconds of motion: step() for tanh; for the exact models, RK4 between located mode switches.
  // `switches` (optional) counts them; `work` (optional) accumulates the work done.
  bool advance(PlantState& s, const Vec2& tau, double h, const Pose* pose = nullptr, int* switches = nullptr,
               PlantWork* work = nullptr) const;
  // Exact models: the joints' modes at s chosen together (a two-joint complementarity problem,
  // enumerated): a joint moving keeps slipping its way; each joint at rest (stuck, or whose
  // velocity has just reached zero) sticks, or slips either way. A choice is admissible when every
  // stuck joint's holding torque is within its breakaway, every joint starting to slip accelerates
  // the way its friction opposes, and holding the stuck joints costs no kinetic energy now (their
  // q̇ is already zero: never a stop by projection). The most stuck admissible choice is taken.
  // Updates s.slip (and removes the drift of stuck joints from s.v) and returns the evaluation
  // at the new modes; `work` receives the energy of that drift correction.
  PlantEval select_modes(PlantState& s, const Vec2& tau, const Pose& pose, PlantWork* work = nullptr) const;
  // The same from an evaluation of s at its present modes.
  PlantEval select_modes(PlantState& s, const Vec2& tau, const PlantEval& at_s, PlantWork* work = nullptr) const;
  // ½ vᵀ (m3 I + Kᵀ Z K) v at an evaluated state.
  double kinetic_energy(const PlantState& s, const PlantEval& e) const;
  const Robot& robot() const { return r_; }
  const PlantFriction& friction() const { return f_; }
  // J: a change of kinetic energy at one instant above this (plus 1e-9 of the energy) is a jump.
  static constexpr double kJumpTolerance = 1e-12;

 private:
  bool exact() const { return f_.model != FrictionModel::tanh; }
  // A switch happened in (s before, t after): a slipping joint reversed or a stuck one must slip.
  bool switched(const PlantState& t, const PlantEval& e) const;
  // Removes from s.v the part that moves the stuck joints (mass-orthogonal, so it never adds
  // energy; both stuck: v = 0, the platform being fixed with both joints); returns the kinetic
  // energy it removed (J).
  double hold_stuck(PlantState& s, const PlantEval& e) const;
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
  EnergyAudit energy() const override;

 private:
  Plant plant_;
  int substeps_;
  PlantState s_;
  Pose pose_;  // full IKM (q, b, d) of s_.x
  int sign_ = 0;
  long switches_ = 0;
  PlantWork work_;
  double kinetic_start_ = 0.0, kinetic_ = 0.0, peak_kinetic_ = 0.0, max_residual_ = 0.0;
};

}  // namespace fivebar
