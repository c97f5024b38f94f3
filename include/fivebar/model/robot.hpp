// Constant parameters of a five-bar robot (Pinocchio's "Model"): geometry, identified dynamics,
// controller defaults. Per-evaluation data lives elsewhere (kinematics.hpp, dynamics.hpp).
#pragma once

#include <cmath>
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
};

// Rules of ControlParams shared by the robot-file reader and the simulator's options (one place):
// cond(A) ≥ 1 for every matrix, so a threshold below 1 would mean "always the reduced model"; the
// sensing rate is an integer multiple, 1..64, of the control rate (the simulator's oversampling).
inline constexpr double kMinCondThreshold = 1.0;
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
  ControlParams control;
};

}  // namespace fivebar
