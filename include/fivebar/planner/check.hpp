// The one path checker (README "What the planner checks"): every point t_i = i·dt of a grid of at
// least 10 kHz and at least kMinGridIntervals intervals over [0, t_f], in time order, first violation reported with its time and pose. The
// planner runs it on its closed form, the optimiser on its optimum (then with torque accounting).
// It decides exactly what evaluating every grid point through the IKM decides
// (tests/test_planner.cpp compares with that brute force), at a fraction of the cost.
#pragma once

#include <limits>
#include <optional>
#include <string_view>

#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/planner/failure.hpp>
#include <fivebar/trajectory/trajectory.hpp>

namespace fivebar {

// The grid's bounds, for every option that sets it (PlanOptions, OptimizeOptions, PathCheckOptions).
inline constexpr double kMinGridRate = 1e4, kMaxGridRate = 1e7;  // Hz
inline constexpr double kMaxGridPoints = 1e9;                    // over the duration (an int index)
// The fewest grid intervals over any plan, whatever its duration: a plan of 0.1 ms on a 10 kHz grid
// would be its two ends only, at rest, and every peak 0 (issue 33). Below 0.1 s at 10 kHz the
// grid is finer than its rate.
inline constexpr int kMinGridIntervals = 1000;
bool valid_grid_rate(double hz);
bool valid_grid_size(double hz, double duration);

struct PathCheckOptions {
  double grid_rate = kMinGridRate;  // Hz, in [10 kHz, 10 MHz]
  // Also evaluate sample_at's feedforward torque at every grid point: its peak, ∫‖τ‖² dt and the
  // check against torque_limit. Every point is then evaluated, and the workspace margin and
  // cond(B) extremes are read from those evaluations instead of being bounded between nodes.
  // The planner checks with torques (the summary's peaks are the checker's, issue 33); |q̇_i| peaks
  // are then measured on the grid too, with or without limits.
  bool torques = false;
  double torque_limit = std::numeric_limits<double>::infinity();  // N·m, with torques
};

// Which check failed.
enum class PathViolation {
  none,
  workspace,    // the path leaves the reachable workspace of the working mode
  type1,        // cond(B) exceeds the robot's max_cond_b
  crossing,     // det A changes sign away from t_s, or more than once
  no_crossing,  // det A never changes sign (the path only touches the locus)
  graze,        // cond(A) exceeds cond_threshold away from t_s without a crossing (near-graze)
  torque,       // with torques: the feedforward torque exceeds the limit
  // The robot's motion limits (Robot::limits, README "Limits"), on every grid point:
  joint_range,         // a joint angle leaves [min, max]
  joint_velocity,      // |q̇_i| exceeds its limit
  joint_acceleration,  // |q̈_i| exceeds its limit
  task_speed,          // |ẋ| exceeds the task-space speed limit
};
inline const char* to_string(PathViolation v) {
  switch (v) {
    case PathViolation::none: return "none";
    case PathViolation::workspace: return "workspace";
    case PathViolation::type1: return "type1";
    case PathViolation::crossing: return "crossing";
    case PathViolation::no_crossing: return "no_crossing";
    case PathViolation::graze: return "graze";
    case PathViolation::torque: return "torque";
    case PathViolation::joint_range: return "joint_range";
    case PathViolation::joint_velocity: return "joint_velocity";
    case PathViolation::joint_acceleration: return "joint_acceleration";
    case PathViolation::task_speed: return "task_speed";
  }
  return "?";
}
std::optional<PathViolation> parse_path_violation(std::string_view s);

// What the check measured. On a refusal: the grid up to the violation; with torques, the torque
// figures and the extremes of the whole grid (up to where the path leaves the workspace).
struct PathCheck {
  PathViolation violation = PathViolation::none;
  int crossings = 0;            // sign changes of det A
  double crossing_time = 0.0;   // s, where the sign changed
  double min_margin = 0.0;      // m, smallest distance inside the reachable annuli
  double max_cond_b = 0.0;      // Type 1 measure
  double time_reduced = 0.0;    // s with cond(A) > threshold (reduced model)
  // With PathCheckOptions::torques:
  Vec2 peak_tau = Vec2::Zero();  // max |τ_i| (N·m)
  double peak_time = 0.0;        // s, where the larger of the two peaks is
  double torque_excess = 0.0;    // max_i |τ_i| - limit (N·m; ≤ 0 when the limit holds)
  double integral_tau2 = 0.0;    // ∫‖τ‖² dt, trapezoid rule on the grid (N²·m²·s)
  // When the robot has motion limits (Robot::limits.any()): the grid's exact peaks, found by branch
  // and bound between nodes (README "Limits"), and for a limit violation the worst one, relative to
  // its limit: `limit_excess` = value - limit in the limit's unit, at `limit_time`, `limit_joint`.
  bool limits_checked = false;
  Vec2 peak_qd = Vec2::Zero(), peak_qdd = Vec2::Zero();  // max |q̇_i| (rad/s), max |q̈_i| (rad/s²)
  Vec2 min_range_margin = Vec2::Zero();                  // rad inside [min, max] (∞ without a range)
  double peak_speed = 0.0;                               // max |ẋ| (m/s)
  double limit_time = 0.0, limit_excess = 0.0, limit_value = 0.0, limit_bound = 0.0;
  int limit_joint = 0;                                   // 0 or 1 (joint limits only)
};

// Checks `trajectory` (its mode, its crossing time and start assembly sign) for `robot`. The
// failure kind is PlanFailure::validation_failed with field "trajectory", the message and
// value.violation saying which check failed; bad_input for bad options, or for a trajectory whose
// crossing time is not its polynomial's t_s or whose start assembly sign is not ±1.
Result<PathCheck, PlanFailure> check_path(const Robot& robot, const Trajectory& trajectory,
                                          const PathCheckOptions& options = {});

}  // namespace fivebar
