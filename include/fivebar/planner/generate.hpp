// Random crossing problems for a robot (benchmarks, Monte Carlo studies, tests): start and end
// reachable on opposite sides of the Type 2 locus and outside the reduced-model region, the
// crossing point where the straight segment between them meets the locus, and a closed-form plan
// that passes every planner check.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <fivebar/planner/plan.hpp>

namespace fivebar {

struct GenerateOptions {
  double min_duration = 0.8, max_duration = 1.5;  // s, t_f drawn uniformly
  double min_margin = 0.005;     // m, start and end this far inside the reachable annuli
  bool within_torque_limit = true;  // keep only plans whose feedforward |τ| ≤ the robot's limit
  // The controller has no authority along t_s where it uses the reduced model: keep start and end
  // out of that region (cond(A) ≤ the threshold) and the time spent in it short.
  double max_time_reduced = 0.1;  // s
  long max_attempts_per_problem = 20000;
};

// Problem i depends on (seed, i) only, so any prefix or shard of a generated set is stable.
// Returns fewer than n problems only if max_attempts_per_problem is exhausted.
std::vector<PlanRequest> generate_problems(const Robot& robot, long n, std::uint64_t seed,
                                           const GenerateOptions& options = {});
// One problem: (seed, index) -> request; none if max_attempts_per_problem found no valid one.
std::optional<PlanRequest> generate_problem(const Robot& robot, std::uint64_t seed, long index,
                                           const GenerateOptions& options = {});

}  // namespace fivebar
