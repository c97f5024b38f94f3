// Closed-loop replay (paper Sec. III-IV): true plant, encoders at the sensing rate, velocities by
// differencing averaged over each control period (oversampling), the CTC law at the control
// rate with zero-order hold, a hold at the end pose, and a verdict judged on the true plant.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fivebar/control/ctc.hpp>
#include <fivebar/control/monitor.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/sim/error.hpp>
#include <fivebar/sim/plant.hpp>
#include <fivebar/sim/reference.hpp>

namespace fivebar {

// The plant's engine: the task-space model of README "Simulation" or MuJoCo (mujoco.hpp, an
// optional build), whose Coulomb friction is its frictionloss (stiction at the Coulomb level).
enum class SimEngine { native, mujoco };
inline const char* to_string(SimEngine e) { return e == SimEngine::native ? "native" : "mujoco"; }
inline std::optional<SimEngine> parse_sim_engine(std::string_view s) {
  if (s == "native") return SimEngine::native;
  if (s == "mujoco") return SimEngine::mujoco;
  return std::nullopt;
}

// What the simulated host does when the monitor raises its alarm (a failed or ambiguous passage):
// carry on with the plan, or hold the current pose on the tracked branch (README "Crossing monitor").
enum class AlarmReaction { carry_on, hold };
inline const char* to_string(AlarmReaction r) { return r == AlarmReaction::hold ? "hold" : "carry-on"; }
inline std::optional<AlarmReaction> parse_alarm_reaction(std::string_view s) {
  if (s == "carry-on") return AlarmReaction::carry_on;
  if (s == "hold") return AlarmReaction::hold;
  return std::nullopt;
}

// Ceres-style options; sim_options(robot) fills every default from the robot file (ControlParams,
// the library's one copy of them).
struct SimOptions {
  // The control law: kind, gains, the multi-model switch on cond(A) at the estimated pose, the
  // torque limit (N·m per actuator; +inf: none) and the model's Coulomb smoothing.
  CtcOptions law;
  double control_rate = ControlParams{}.control_rate;  // Hz (ZOH between control instants)
  double sensing_rate = ControlParams{}.sensing_rate;  // Hz, an integer multiple (1..64) of the control rate
  int substeps = 0;                  // RK4 steps per sensing period, 0..1000; 0: auto_substeps() (README, convergence study)
  SimEngine engine = SimEngine::native;
  FrictionModel plant_friction = FrictionModel::tanh;  // the plant's friction model (friction.hpp); mujoco: coulomb only
  double plant_friction_smoothing = ControlParams{}.coulomb_smoothing;  // rad/s, tanh only: plant's Coulomb tanh(qd / this); 0: exact sign
  double encoder_resolution = 0.0;   // rad per count, 0 (ideal encoders) or [1e-9, 0.1)
  double velocity_noise = 0.0;       // rad/s, σ of white noise on each measured velocity, [0, 10]
  std::uint64_t noise_seed = 0;      // of that noise (run_trials: one stream per trial)
  bool delay = false;                // apply each command one control period late
  double hold = 0.5;                 // s at the end pose after t_f before judging, [0, 3600]
  double tolerance = 1e-3;           // m, final position error allowed (> 0)
  double max_cond_b = ControlParams{}.max_cond_b;  // Type 1 clearance the plant must keep (the planner's)
  bool strict = false;               // also require that the torque never saturated
  // Effort part of the verdict: no saturated control step and no applied torque jump above this
  // between consecutive control steps (N·m; +inf: jumps are only reported).
  double max_torque_jump = std::numeric_limits<double>::infinity();
  // The crossing monitor (README "Crossing monitor"), fed with the encoder readings at the sensing
  // rate; its encoder resolution is encoder_resolution. With tracked_branch the law's pose
  // estimate is the monitor's assembly mode instead of the DKM solution nearest the desired pose.
  MonitorOptions monitor;
  bool tracked_branch = false;
  AlarmReaction on_alarm = AlarmReaction::carry_on;
};
// Every default from the robot file (gains, rates, threshold, torque limit, smoothing, clearance).
SimOptions sim_options(const Robot& robot, ControllerKind law = ControllerKind::multi_model);
// The range rules of SimOptions (kind bad_option, field "SimOptions::hold", "CtcOptions::cond_threshold", ...).
Result<void, SimError> validate(const SimOptions& options);
// RK4 steps per sensing period for a plant friction model, from the convergence study in the
// README "Friction and the integration step".
int auto_substeps(FrictionModel model, double plant_friction_smoothing, double sensing_rate);
int auto_substeps(const SimOptions& options);

enum class SimFailure {
  none,
  workspace,       // the true end-effector left the reachable workspace
  type1,           // cond(B) of the true plant exceeded max_cond_b
  joint_range,     // a joint of the true plant left the robot's joint range (README "Limits")
  diverged,        // the law produced a non-finite torque (single model at a singular A), or the engine could not go on
  not_crossed,     // the plant did not change assembly mode as planned
  final_error,     // crossed, but the final position error is above the tolerance
  saturated,       // --strict only: the effort part failed (the torque limit was reached, or a jump above max_torque_jump)
};
const char* to_string(SimFailure f);
std::optional<SimFailure> parse_sim_failure(std::string_view s);

// The verdict's parts (README "Verdict"), each judged on the true plant; validated = crossed ∧
// accurate ∧ safe (∧ effort with --strict).
enum class VerdictPart { crossed, accurate, safe, effort };
inline constexpr int kVerdictParts = 4;
inline const char* to_string(VerdictPart p) {
  switch (p) {
    case VerdictPart::crossed: return "crossed";
    case VerdictPart::accurate: return "accurate";
    case VerdictPart::safe: return "safe";
    case VerdictPart::effort: return "effort";
  }
  return "?";
}

// Verdict and figures (Ceres-style summary); all from the true plant unless named otherwise.
struct SimReport {
  bool validated = false;
  SimFailure failure = SimFailure::none;  // the first reason in the order of the enum
  // the parts: crossed (planned assembly mode and number of crossings), accurate (final error
  // within tolerance), safe (no Type 1, stays in the workspace and in the joint ranges, finite
  // commands), effort (no saturation, no torque jump above SimOptions::max_torque_jump, no joint
  // velocity or task speed above the robot's limits)
  bool part[kVerdictParts] = {false, false, false, false};
  bool passed(VerdictPart p) const { return part[static_cast<int>(p)]; }
  // crossing
  bool crossed = false;         // changed assembly mode exactly as planned and ended in the planned one
  int planned_crossings = 0, plant_crossings = 0;
  int planned_final_assembly = 0, final_assembly = 0;
  double crossing_time = -1.0;  // s, last sign change of the plant (-1: none)
  // m, the plant's smallest alignment margin over the run, min(l2 + l3 - |BD|, |BD| - |l2 - l3|)
  // in its own lengths at the sensing instants: ~0 where it passed through the Type 2 set, the
  // distance by which it stayed short where it turned back (README "Robust crossings")
  double min_alignment = std::numeric_limits<double>::infinity();
  // m, the same margin at the last sensing instant: ~0 for a run that ended on the Type 2 set
  double final_alignment = std::numeric_limits<double>::infinity();
  // end state
  double final_error = 0.0;     // m, |x_des(end) - x| after the hold
  double final_joint_error = 0.0;  // rad, ‖q_des - q‖ after the hold
  bool within_tolerance = false;
  // safety
  bool left_workspace = false, type1 = false, diverged = false;
  double max_cond_b = 0.0;
  double stop_time = -1.0;      // s, when the run was cut short (-1: ran to the end)
  std::string stop_reason;
  // torques
  Vec2 peak_commanded = Vec2::Zero(), peak_applied = Vec2::Zero();  // N·m, max |.| per joint
  int saturated_steps = 0, control_steps = 0;
  double max_torque_jump = 0.0;  // N·m, largest |Δτ| applied between consecutive control steps
  // motion limits of the model robot (README "Limits"), judged on the true plant at every sensing
  // instant: its largest |q̇_i| (K v of the plant's pose, regular at Type 2) and |ẋ|, the smallest
  // margin inside each joint range (∞ without one), and which limits were broken
  Vec2 peak_qd = Vec2::Zero();
  double peak_speed = 0.0;
  Vec2 min_range_margin = Vec2::Constant(std::numeric_limits<double>::infinity());
  bool over_velocity = false, over_speed = false, out_of_range = false;
  // tracking (true plant, every sensing period, trajectory and hold)
  double rms_joint_error = 0.0, max_joint_error = 0.0;  // rad, ‖q_des - q‖
  double rms_cart_error = 0.0, max_cart_error = 0.0;    // m, ‖x_des - x‖
  double time_reduced = 0.0;    // s the law used the reduced model
  int dkm_failures = 0;         // control steps where the measured q had no DKM solution
  double duration = 0.0;        // s simulated
  // the plant's energy account (engine.hpp): work–energy balance, friction work ≤ 0, no jump
  EnergyAudit energy;
  // the crossing monitor: each passage with the plant's truth, and the alarm
  struct MonitorRecord {
    Passage passage;                    // what the monitor decided, from the encoders
    int plant_before = 0, plant_after = 0;  // the true plant's assembly mode at the passage's start and decision
    double plant_closest = 0.0;         // s, the true plant's smallest margin in the passage
    bool correct() const {              // a decision (not ambiguous) that matches the plant
      return passage.outcome != PassageOutcome::ambiguous &&
             (passage.outcome == PassageOutcome::crossed) == (plant_before != plant_after);
    }
  };
  std::vector<MonitorRecord> passages;
  int monitor_final_assembly = 0;
  bool alarm = false;           // the monitor's mode differed from the plan's outside a passage, or a passage was ambiguous
  double alarm_time = -1.0;     // s (-1: none)
};

// One row per sensing period (README "Simulation log").
struct SimLogRow {
  double t = 0;
  Vec2 x_des = Vec2::Zero(), x = Vec2::Zero(), q_des = Vec2::Zero(), q = Vec2::Zero();
  Vec2 tau_cmd = Vec2::Zero(), tau = Vec2::Zero();
  double cond_a = 0;
  int model = 1, assembly = 0, assembly_des = 0;
};

// Replays `ref` on the plant `truth` with a law built on the nominal `model` (options.law). The
// reference should come from make_reference() (or be known to lie in the workspace). `log`, when
// given, receives one row per sensing period. Refused (bad_option) when validate() refuses the
// options, or when the replay is longer than kMaxSimPeriods sensing periods (kMaxLogRows with a
// log); a failed crossing is a verdict in the report, not an error.
// Bounds on one replay (README "Bad input"): ~0.8 µs per sensing period on the bundled robot, so
// 1e8 periods take about 80 s; a log row is some 140 B in memory and 370 B of CSV.
inline constexpr double kMaxSimPeriods = 1e8;
inline constexpr double kMaxLogRows = 1e7;
// The bounds above for one replay of `ref` (with_log: also kMaxLogRows); simulate() and
// run_trials() refuse before they start.
Result<void, SimError> validate_length(const ReferenceTrajectory& ref, const SimOptions& options, bool with_log);
Result<SimReport, SimError> simulate(const Robot& model, const Robot& truth, const ReferenceTrajectory& ref,
                                     const SimOptions& options, std::vector<SimLogRow>* log = nullptr);
// The same on a given engine (reset() to the reference's start here); `truth` is the robot the
// engine was built from (its geometry judges the Type 1 clearance).
Result<SimReport, SimError> simulate(const Robot& model, const Robot& truth, PlantEngine& engine,
                                     const ReferenceTrajectory& ref, const SimOptions& options,
                                     std::vector<SimLogRow>* log = nullptr);

}  // namespace fivebar
