// Constant parameters of a five-bar robot (Pinocchio's "Model"): geometry, identified dynamics,
// controller defaults. Per-evaluation data lives elsewhere (kinematics.hpp, dynamics.hpp).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace fivebar {

// Frame (README "Conventions"): A = (-a/2, 0), E = (a/2, 0); AB = l1, BC = l2, CD = l3, ED = l4. Metres.
struct Geometry {
  double a = 0.0;
  double l1 = 0.0;
  double l2 = 0.0;
  double l3 = 0.0;
  double l4 = 0.0;
};

// Inverse-kinematics branch. leg1 = +1: B lies left of the line A->C; leg2 = -1: D lies right of
// the line E->C. Default (+1, -1) is "elbows out" (README "Conventions").
struct WorkingMode {
  int leg1 = +1;
  int leg2 = -1;
  friend bool operator==(WorkingMode l, WorkingMode r) { return l.leg1 == r.leg1 && l.leg2 == r.leg2; }
  friend bool operator!=(WorkingMode l, WorkingMode r) { return !(l == r); }
};

// Names: "+-" / "elbows-out" (default), "-+" / "elbows-in", "++", "--" (signs of leg1, leg2).
inline std::optional<WorkingMode> parse_working_mode(std::string_view s) {
  if (s == "elbows-out") return WorkingMode{+1, -1};
  if (s == "elbows-in") return WorkingMode{-1, +1};
  if (s.size() == 2 && (s[0] == '+' || s[0] == '-') && (s[1] == '+' || s[1] == '-'))
    return WorkingMode{s[0] == '+' ? 1 : -1, s[1] == '+' ? 1 : -1};
  return std::nullopt;
}
inline std::string to_string(WorkingMode m) {
  return std::string(1, m.leg1 > 0 ? '+' : '-') + (m.leg2 > 0 ? '+' : '-');
}

// Identified model of eq. 19 (SI: kg, kg·m², N·m, N·m·s).
struct DynamicParams {
  double m3 = 0.0;   // equivalent mass at C
  double zz1 = 0.0;  // actuator-side inertia, joint 1
  double zz2 = 0.0;  // actuator-side inertia, joint 2
  double fs1 = 0.0;  // Coulomb friction, joint 1
  double fs2 = 0.0;  // Coulomb friction, joint 2
  double fv1 = 0.0;  // viscous friction, joint 1
  double fv2 = 0.0;  // viscous friction, joint 2
};

// Friction beyond eq. 19, for the simulator's exact friction models (README "Friction and the
// integration step"); the paper identifies only fs and fv. The breakaway (static) torque of a
// joint is max(fs_static, fs): a robot without these values has plain Coulomb friction.
struct FrictionParams {
  double fs_static1 = 0.0;          // N·m, breakaway torque, joint 1
  double fs_static2 = 0.0;          // N·m, breakaway torque, joint 2
  double stribeck_velocity = 0.0;   // rad/s, of fs_static - fs decaying as exp(-(qd/vs)²); 0: none
};

// Which velocity the controller's friction term is evaluated at (control/ctc.hpp).
enum class FrictionCompensation { measured, desired, none, desired_error };
// "measured", "desired", "none", "desired+error".
inline const char* to_string(FrictionCompensation f) {
  switch (f) {
    case FrictionCompensation::measured: return "measured";
    case FrictionCompensation::desired: return "desired";
    case FrictionCompensation::none: return "none";
    case FrictionCompensation::desired_error: return "desired+error";
  }
  return "?";
}
inline std::optional<FrictionCompensation> parse_friction_compensation(std::string_view s) {
  for (FrictionCompensation f : {FrictionCompensation::measured, FrictionCompensation::desired, FrictionCompensation::none,
                                 FrictionCompensation::desired_error})
    if (s == to_string(f)) return f;
  return std::nullopt;
}

// Controller and validation parameters of the robot file's `control` section. The defaults below
// are the library's only copy of them: CtcOptions, SimOptions and WorkspaceOptions take theirs from
// here (paper Sec. IV-B, V-B; README "Where the physics and the paper disagree" for the gains).
struct ControlParams {
  double kp = 1150.0;               // 1/s², Kp of eq. 11 (the paper's value, eq. 18)
  double kd = 70.0;                 // 1/s, Kd of eq. 11 (eq. 18)
  double control_rate = 250.0;      // Hz
  double sensing_rate = 1000.0;     // Hz
  double cond_threshold = 30.0;     // cond(A) above which the reduced model (eq. 16) is used
  double torque_limit = 20.0;       // N·m per actuator (assumed: the paper gives none)
  double max_cond_b = 10.0;         // Type 1 clearance: cond(B) must stay below this
  double coulomb_smoothing = 0.05;  // rad/s: sign(qd) is replaced by tanh(qd / this)
  // Controller's friction term at the measured velocity (the paper's), the desired one or none
  // (control/ctc.hpp); integral gain and clamp (0: the paper's PD law).
  FrictionCompensation friction_compensation = FrictionCompensation::measured;
  double ki = 0.0;                  // 1/s³
  double integral_limit = 0.01;     // rad·s
};

// Motion limits of the robot file's optional `limits` section (README "Limits"). Infinite (the
// default) means no limit. A joint range [min, max] holds for the angle modulo 2π (q is measured
// as in model/kinematics.hpp, in (-π, π]); a width max - min ≥ 2π is no limit.
struct Limits {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  std::array<double, 2> joint_velocity = {kNone, kNone};      // rad/s, |q̇_i|
  std::array<double, 2> joint_acceleration = {kNone, kNone};  // rad/s², |q̈_i|
  std::array<double, 2> joint_min = {-kNone, -kNone}, joint_max = {kNone, kNone};  // rad
  double task_speed = kNone;                                  // m/s, |ẋ|
  static constexpr double kTwoPi = 6.283185307179586476925;
  bool has_range(int joint) const {
    return std::isfinite(joint_min[joint]) && std::isfinite(joint_max[joint]) &&
           joint_max[joint] - joint_min[joint] < kTwoPi;
  }
  // q's offset from the middle of joint j's range modulo 2π, in [-π, π]; the half width; and the
  // margin inside the range (< 0 outside, ∞ without a range).
  double range_offset(int j, double q) const { return std::remainder(q - 0.5 * (joint_min[j] + joint_max[j]), kTwoPi); }
  double range_half(int j) const { return 0.5 * (joint_max[j] - joint_min[j]); }
  double range_margin(int j, double q) const {
    return has_range(j) ? range_half(j) - std::abs(range_offset(j, q)) : kNone;
  }
  bool any() const {
    return std::isfinite(joint_velocity[0]) || std::isfinite(joint_velocity[1]) ||
           std::isfinite(joint_acceleration[0]) || std::isfinite(joint_acceleration[1]) || has_range(0) ||
           has_range(1) || std::isfinite(task_speed);
  }
};

// The ranges a robot's values may take (README "Robot files"), shared by the robot-file reader and
// the simulator's options, each in one place. They are generous for a planar five-bar: a value
// outside is a unit or typing error (a mass in grams, a rate in kHz), refused, not warned about.
struct Range {
  double lo, hi;
  bool lo_open;  // lo itself excluded
  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && x <= hi; }
};
namespace ranges {
inline constexpr Range length{0.0, 10.0, true};            // m: a, l1 .. l4
inline constexpr Range mass{1e-4, 1e3, false};             // kg: m3
inline constexpr Range inertia{1e-7, 1e2, false};          // kg·m²: zz1, zz2
inline constexpr Range friction{0.0, 1e4, false};          // N·m, N·m·s: fs1, fs2, fv1, fv2
inline constexpr Range kp{0.0, 1e7, true};                 // 1/s²
inline constexpr Range kd{0.0, 1e4, true};                 // 1/s
inline constexpr Range control_rate{1.0, 2e4, false};      // Hz: at least 1 Hz, at most 20 kHz
inline constexpr Range sensing_rate{1.0, 1e6, false};      // Hz
// cond(A) ≥ 1 for every matrix: a threshold of 1 or less would mean "always the reduced model".
inline constexpr Range cond_threshold{1.0, 1e6, true};
inline constexpr Range torque_limit{0.0, 1e5, true};       // N·m
inline constexpr Range max_cond_b{1.0, 1e6, true};
inline constexpr Range coulomb_smoothing{0.0, 10.0, true};  // rad/s
inline constexpr Range stribeck_velocity{0.0, 10.0, false};  // rad/s (0: no Stribeck effect)
inline constexpr Range ki{0.0, 1e9, false};                 // 1/s³ (0: no integral action)
inline constexpr Range integral_limit{0.0, 1e3, true};      // rad·s
inline constexpr Range joint_velocity{0.0, 1e4, true};      // rad/s
inline constexpr Range joint_acceleration{0.0, 1e7, true};  // rad/s²
inline constexpr Range joint_angle{-7.0, 7.0, false};       // rad: a range's ends, within ±2π and a little
inline constexpr Range task_speed{0.0, 1e3, true};          // m/s
}  // namespace ranges
// "must be > 0", "must be >= 1e-4" or "must be at most 10": why x is outside r (empty if inside).
std::string outside(const Range& r, double x);

// The sensing rate is an integer multiple, 1..64, of the control rate (the simulator's oversampling).
inline constexpr double kMinCondThreshold = ranges::cond_threshold.lo;
inline constexpr int kMaxSensingPerControl = 64;
inline bool rates_compatible(double sensing_rate, double control_rate) {
  const double ratio = sensing_rate / control_rate;
  const double k = static_cast<double>(static_cast<long long>(ratio + 0.5));
  return ratio >= 1 - 1e-9 && ratio <= kMaxSensingPerControl + 1e-9 && std::abs(ratio - k) <= 1e-9 * k;
}

struct Robot {
  std::string name;
  Geometry geometry;
  Geometry precision;         // calibration precision of each length (Table I)
  WorkingMode working_mode;
  DynamicParams dynamics;
  DynamicParams uncertainty;  // the paper's ± values, taken as one standard deviation
  FrictionParams friction;     // optional `friction` section (assumed values on the bundled robot)
  FrictionParams friction_uncertainty;
  ControlParams control;
  Limits limits;               // optional `limits` section (none: no motion limit)
};

}  // namespace fivebar
