// Joint-space computed torque control (paper Sec. III, eq. 11-16), single- and multi-model.
// Embeddable: no I/O, no allocation in step(); the law holds only constant parameters.
#pragma once

#include <limits>
#include <optional>
#include <string_view>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/robot.hpp>

namespace fivebar {

enum class ControllerKind {
  multi_model,   // eq. 15 where cond(A) ≤ threshold at the estimated pose, eq. 16 (τ = w_b) above
  single_model,  // eq. 15 always: degenerates near a Type 2 singularity (the paper's point)
};
// "multi-model", "single-model".
inline const char* to_string(ControllerKind k) { return k == ControllerKind::single_model ? "single-model" : "multi-model"; }
inline std::optional<ControllerKind> parse_controller_kind(std::string_view s) {
  if (s == "multi-model") return ControllerKind::multi_model;
  if (s == "single-model") return ControllerKind::single_model;
  return std::nullopt;
}

// Which velocity the law's friction term τ_f(q̇) of eq. 15-16 is evaluated at (viscous and
// Coulomb alike). The paper's law uses the measured one.
// (FrictionCompensation is declared with the robot file's ControlParams, model/robot.hpp:)
//   measured  τ_f(q̇ measured)
//   desired   τ_f(q̇ desired): free of velocity noise, but blind to a joint that lags
//   none      no friction term
//   desired+error  viscous at q̇_d, Coulomb at sgn(q̇_d + (Kp/Kd) e): near rest the Coulomb term
//             pushes towards the goal, so a joint held by stiction is not left short of it

// Defaults are the robot file's (ControlParams), except the torque limit: none.
struct CtcOptions {
  ControllerKind kind = ControllerKind::multi_model;
  double kp = ControlParams{}.kp;  // 1/s², Kp of eq. 11
  double kd = ControlParams{}.kd;  // 1/s, Kd of eq. 11
  double cond_threshold = ControlParams{}.cond_threshold;  // cond(A) above which the multi-model law uses eq. 16
  double torque_limit = std::numeric_limits<double>::infinity();  // N·m per actuator; inf: none
  double coulomb_smoothing = ControlParams{}.coulomb_smoothing;  // rad/s, the model's sign(qd) = tanh(qd / this)
  FrictionCompensation friction_compensation = ControlParams{}.friction_compensation;
  // Integral action (a PID computed torque law): q̈_c += ki ∫e dt, each ∫e clamped to
  // ±integral_limit and not integrated while that joint's torque saturates (anti-windup).
  // ki = 0 (the paper's PD law) needs no state; ki > 0 needs step(ref, meas, state, dt).
  double ki = ControlParams{}.ki;                          // 1/s³
  double integral_limit = ControlParams{}.integral_limit;  // rad·s
};
// Options from the robot file's control section (gains, threshold, limit, smoothing).
CtcOptions ctc_options(const Robot& robot, ControllerKind kind = ControllerKind::multi_model);

// Desired state at the control instant: joints (what the law tracks) and pose (the DKM hint).
struct CtcReference {
  Vec2 x = Vec2::Zero();  // desired end-effector position (m)
  Vec2 q = Vec2::Zero(), qd = Vec2::Zero(), qdd = Vec2::Zero();  // rad, rad/s, rad/s²
};
struct CtcMeasurement {
  Vec2 q = Vec2::Zero();   // encoder positions (rad)
  Vec2 qd = Vec2::Zero();  // filtered velocities (rad/s)
  // The assembly mode of the pose estimate: 0, the DKM solution nearest the desired pose (the
  // paper's, Sec. III-A); +1 / -1, that solution (the crossing monitor's tracked mode).
  int assembly = 0;
};
struct CtcCommand {
  Vec2 tau_commanded = Vec2::Zero();  // N·m, what the model asked for (may be huge, or non-finite)
  Vec2 tau = Vec2::Zero();            // N·m, after saturation at the torque limit: what is applied
  bool saturated = false;
  bool finite = true;       // false: the full model was evaluated at a singular A (single-model law)
  int model = 1;            // 1 full (eq. 15), 2 reduced (eq. 16)
  double cond_a = 0.0;      // cond(A) at the estimated pose (+inf where the DKM has no solution)
  bool dkm_ok = true;       // false: measured q outside the DKM's domain (|BD| > l2 + l3)
  Vec2 x_estimate = Vec2::Zero();  // DKM solution nearest the desired pose (Sec. III-A), or of the given mode
};

// The law's memory between control periods (integral action only).
struct CtcState {
  Vec2 integral = Vec2::Zero();  // rad·s, ∫ (q_des - q) dt
};

// tau = law.step(reference, measurement), once per control period.
class CtcLaw {
 public:
  CtcLaw(const Robot& model, const CtcOptions& options);
  // The PD law (eq. 11): ignores ki.
  CtcCommand step(const CtcReference& ref, const CtcMeasurement& meas) const;
  // With integral action: `state` carries ∫e, dt is the control period (s).
  CtcCommand step(const CtcReference& ref, const CtcMeasurement& meas, CtcState& state, double dt) const;
  const CtcOptions& options() const { return opt_; }

 private:
  CtcCommand compute(const CtcReference& ref, const CtcMeasurement& meas, const Vec2& integral) const;
  Geometry g_;
  DynamicParams p_;
  // p_ split once for the friction term: without friction, viscous only, Coulomb only.
  DynamicParams rigid_, viscous_, coulomb_;
  CtcOptions opt_;
};

}  // namespace fivebar
