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
};

}  // namespace fivebar
