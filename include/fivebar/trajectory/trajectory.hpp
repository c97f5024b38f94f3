// The trajectory as a value (README "Using the library"): its polynomial with the time scaling, the
// working mode its joint values belong to, and the crossing it was planned with; plus the joint-space
// samples that the files carry (README "CSV columns") and sample_at(robot, trajectory, t).
#pragma once

#include <optional>
#include <vector>

#include <fivebar/model/kinematics.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/trajectory/polynomial.hpp>

namespace fivebar {

// The Type 2 crossing of a trajectory (the YAML `crossing` block).
struct Crossing {
  double time = 0.0;                   // t_s (s)
  Vec2 null_direction = Vec2::Zero();  // t_s at the crossing point: the null direction of A (eq. 5)
  int start_assembly = 0;              // planned assembly sign before t_s (±1; 0: unknown)
  int end_assembly = 0;                // and after it
};

struct Trajectory {
  CrossingPolynomial poly;  // x(t) for 0 ≤ t ≤ poly.tf, at rest at both ends
  WorkingMode mode;         // IKM branch of the joint values
  Crossing crossing;
  double duration() const { return poly.tf; }
};

// One output row (README "CSV columns").
struct Sample {
  long k = 0;  // index in the sampled sequence: t = k / rate (the last row, at tf, may be off the grid)
  double t = 0;
  Vec2 x = Vec2::Zero(), xd = Vec2::Zero(), xdd = Vec2::Zero();
  Vec2 q = Vec2::Zero(), qd = Vec2::Zero(), qdd = Vec2::Zero();
  Vec2 tau = Vec2::Zero();           // the total feedforward torque, friction included
  Vec2 tau_friction = Vec2::Zero();  // its friction part Fv qd + Fs tanh(qd / coulomb_smoothing) (eq. 24)
  double cond_a = 0;
  int model = 1;  // 1 full (eq. 15), 2 reduced (eq. 16)
};

// Joint-space sample and nominal feedforward torque at time t, with the controller's model switch
// at robot.control.cond_threshold. No allocation. False where the IKM fails (never on a plan that
// passed check_path, planner/check.hpp).
bool sample_at(const Robot& robot, const Trajectory& trajectory, double t, Sample& out);

// Samples at k / rate, k = 0, 1, ... plus a last row at tf when tf is not a multiple of 1/rate.
// False if any sample failed.
bool sample(const Robot& robot, const Trajectory& trajectory, double rate, std::vector<Sample>& out);

// A trajectory as read back from a file (io/trajectory_file.hpp) and replayed by the simulator
// (sim/reference.hpp): its samples, and the exact trajectory when the file records one.
struct RecordedTrajectory {
  std::vector<Sample> samples;
  bool has_joint_columns = false;   // q1, q2, q1d, q2d, q1dd, q2dd present
  bool has_torque_columns = false;  // tau1, tau2, cond_a, model present
  bool has_friction_columns = false;  // tau1_friction, tau2_friction present
  std::optional<WorkingMode> working_mode;   // the working mode the file was planned in, if recorded
  std::optional<Limits> limits;              // the motion limits it was checked against, if recorded (README "Limits")
  std::optional<double> cond_threshold;      // controller.cond_threshold it was designed for, if recorded (README "Robust crossings")
  // The robot file it was planned with, as recorded (a YAML's robot block, a CSV's sidecar): the
  // path as written there (relative to the recording file) and its SHA-256; empty if not recorded.
  std::string robot_file, robot_sha256;
  std::optional<CrossingPolynomial> polynomial;  // the exact polynomial, if recorded
  std::optional<Crossing> crossing;          // the planned crossing, if recorded (0 signs: unknown)
  // The exact trajectory when the polynomial is recorded: its mode is working_mode (the default
  // when not recorded), its crossing the recorded one (else at the polynomial's t_s).
  std::optional<Trajectory> exact() const {
    if (!polynomial) return std::nullopt;
    Trajectory t;
    t.poly = *polynomial;
    t.mode = working_mode.value_or(WorkingMode{});
    if (crossing) t.crossing = *crossing;
    else t.crossing.time = polynomial->ts;
    return t;
  }
};

}  // namespace fivebar
