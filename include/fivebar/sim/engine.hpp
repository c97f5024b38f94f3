// A true plant the closed loop (simulate.hpp) can drive: its state at the sensing instants and one
// sensing period of motion under a torque held constant (zero-order hold). Implementations: the
// task-space plant of README "Simulation" (plant.hpp, NativeEngine) and, optionally, MuJoCo
// (mujoco.hpp), an engine that knows nothing of the five-bar's Jacobians.
#pragma once

#include <fivebar/model/kinematics.hpp>

namespace fivebar {

// The true plant at one instant.
struct EngineSample {
  Pose pose;               // actuated joints q (what the encoders read), elbows b, d, end-effector c
  Vec2 v = Vec2::Zero();   // end-effector velocity (m/s)
};

// What happened during one advance().
struct AdvanceResult {
  bool ok = true;              // false: the plant left the workspace or the engine failed (why says which)
  const char* why = nullptr;   // static text, set when !ok
  int sign_changes = 0;        // changes of the assembly mode (sign of det A) seen at the engine's own steps
  double last_change = -1.0;   // s from the start of the interval to the last of them (-1: none)
};

// The plant's energy account over a run (docs/simulation.md, "Energy audit"): the work–energy
// balance E_k(end) − E_k(start) = actuator work + friction work must close to the integrator's
// error, friction work is never positive, and no instant changes the kinetic energy (`jumps`).
struct EnergyAudit {
  bool available = false;       // false: the engine keeps no account
  double kinetic_start = 0.0;   // J, at reset()
  double kinetic_end = 0.0;     // J, now
  double peak_kinetic = 0.0;    // J, largest at the sensing instants
  double actuator_work = 0.0;   // J, ∫ τ·q̇ dt
  double friction_work = 0.0;   // J, ∫ −τ_f·q̇ dt (joint friction, ≤ 0)
  double other_work = 0.0;      // J, what else the engine exchanged (MuJoCo: its soft constraints); 0 native
  double max_residual = 0.0;    // J, the largest |balance residual| at the sensing instants
  long jumps = 0;               // instants where E_k jumped (a mode switch or correction)
  double max_jump = 0.0;        // J, the largest such change
  long unresolved_steps = 0;    // steps whose stick-slip chatter outran the located switches (native)
  double residual() const { return kinetic_end - kinetic_start - actuator_work - friction_work - other_work; }
};

class PlantEngine {
 public:
  virtual ~PlantEngine() = default;
  virtual const char* name() const = 0;  // "native", "mujoco"
  // Places the plant at rest at end-effector position x (in the truth's working mode); false if x
  // is not reachable.
  virtual bool reset(const Vec2& x) = 0;
  virtual EngineSample sample() const = 0;
  // Moves the plant for dt seconds under the applied torque tau (N·m), held constant.
  virtual AdvanceResult advance(const Vec2& tau, double dt) = 0;
  // The energy account since reset() (available = false if the engine keeps none).
  virtual EnergyAudit energy() const { return {}; }
};

}  // namespace fivebar
