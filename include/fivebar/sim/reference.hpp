// The desired trajectory the simulator replays: a plan's polynomial evaluated exactly, or
// samples (x, ẋ, ẍ per axis) joined by quintic Hermite pieces, so that position, velocity and
// acceleration stay consistent at any rate. After the last sample it holds the end pose at rest.
#pragma once

#include <string>
#include <vector>

#include <fivebar/model/result.hpp>
#include <fivebar/planner/crossing_polynomial.hpp>
#include <fivebar/planner/plan.hpp>

namespace fivebar {

class ReferenceTrajectory {
 public:
  static ReferenceTrajectory from_polynomial(const CrossingPolynomial& poly);
  // At least two samples with strictly increasing t (read_trajectory guarantees it).
  static ReferenceTrajectory from_samples(std::vector<Sample> samples);

  double t_begin() const { return t0_; }
  double t_end() const { return t1_; }
  // Task position, velocity, acceleration at t; before t_begin / after t_end the start / end
  // pose at rest.
  void evaluate(double t, Vec2& x, Vec2& v, Vec2& a) const;

 private:
  bool has_poly_ = false;
  CrossingPolynomial poly_;
  std::vector<Sample> samples_;
  double t0_ = 0.0, t1_ = 0.0;
};

// Checks a reference before a replay: it starts and ends at rest (|ẋ| ≤ 1e-6 m/s, ẍ free), lasts
// at most 3600 s, and the path sampled at `rate` (Hz) stays reachable in the robot's working mode. `index` in the error's input
// is the sample index where the file was wrong, or -1 for a time on the replay grid.
struct ReferenceCheck {
  bool ok = true;
  long sample_index = -1;  // first offending sample of the file, or -1
  double time = 0.0;       // s, time of the problem
  std::string message;
};
ReferenceCheck check_reference(const Robot& robot, const std::vector<Sample>& samples,
                               const ReferenceTrajectory& ref, double rate);

}  // namespace fivebar
