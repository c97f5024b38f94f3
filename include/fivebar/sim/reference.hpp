// The desired trajectory the simulator replays: an exact trajectory's polynomial evaluated exactly,
// or samples (x, ẋ, ẍ per axis) joined by quintic Hermite pieces, so that position, velocity and
// acceleration stay consistent at any rate. After the last sample it holds the end pose at rest.
#pragma once

#include <vector>

#include <fivebar/model/result.hpp>
#include <fivebar/model/robot.hpp>
#include <fivebar/sim/error.hpp>
#include <fivebar/trajectory/trajectory.hpp>

namespace fivebar {

class ReferenceTrajectory {
 public:
  // The polynomial, and the planned crossing when its assembly signs are known.
  static ReferenceTrajectory from_trajectory(const Trajectory& trajectory);
  // At least two samples with strictly increasing t (the trajectory reader guarantees it).
  static ReferenceTrajectory from_samples(std::vector<Sample> samples);

  double t_begin() const { return t0_; }
  double t_end() const { return t1_; }
  // Task position, velocity, acceleration at t; before t_begin / after t_end the start / end
  // pose at rest.
  void evaluate(double t, Vec2& x, Vec2& v, Vec2& a) const;
  // The planned crossing (one Type 2 crossing from start_assembly to end_assembly), or nullptr when
  // the reference does not record it (samples only); the verdict then counts the reference's own
  // sign changes.
  const Crossing* crossing() const { return has_crossing_ ? &crossing_ : nullptr; }
  // Records the planned crossing (ignored unless both assembly signs are known).
  void set_crossing(const Crossing& c) {
    crossing_ = c;
    has_crossing_ = c.start_assembly != 0 && c.end_assembly != 0;
  }

 private:
  bool has_poly_ = false, has_crossing_ = false;
  CrossingPolynomial poly_;
  Crossing crossing_;
  std::vector<Sample> samples_;
  double t0_ = 0.0, t1_ = 0.0;
};

// The reference a replay of `recorded` on `robot` follows, after the checks that it suits the robot
// (README "Simulation"): a recorded working mode is the robot's; joint columns, when present, are
// the robot's IKM of the poses (1e-6 rad); it starts and ends at rest (|ẋ| ≤ 1e-6 m/s); it lasts at
// most 3600 s; every sample and the path sampled at `rate` (Hz) are reachable in the robot's working
// mode; a recorded crossing goes between the assembly modes the path has on this robot. The exact
// polynomial is used when recorded, else the samples. Refusals are bad_trajectory, with index the
// first offending sample of the file, or -1 for a time on the replay grid.
Result<ReferenceTrajectory, SimError> make_reference(const Robot& robot, const RecordedTrajectory& recorded,
                                                     double rate);

}  // namespace fivebar
