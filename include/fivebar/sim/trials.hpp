// True plants for the simulator (nominal, scaled by factors, or drawn from the identification
// uncertainty) and the Monte Carlo over sampled plants, deterministic for a seed whatever the
// number of worker threads.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <fivebar/model/result.hpp>
#include <fivebar/sim/simulate.hpp>

namespace fivebar {

struct PlantSpec {
  enum class Kind { nominal, scaled, sampled };
  Kind kind = Kind::nominal;
  DynamicParams factors{1, 1, 1, 1, 1, 1, 1};  // scaled: multiplies each nominal parameter
  std::string text = "nominal";                // as given
};
inline const char* to_string(PlantSpec::Kind k) {
  return k == PlantSpec::Kind::nominal ? "nominal" : k == PlantSpec::Kind::scaled ? "scaled" : "sampled";
}
// "nominal", "sampled", or "scaled:NAME=F,..." with NAME in m3, zz1, zz2, fs1, fs2, fv1, fv2 and
// zz, fs, fv for both joints; F a finite factor > 0. Errors (bad_option, field "PlantSpec") name
// the entry and why.
Result<PlantSpec, SimError> parse_plant_spec(const std::string& text);

// The true robot of trial `trial`. sampled: every dynamic parameter ~ N(value, uncertainty) and
// every length ~ N(value, precision), each truncated at 3σ, from a generator seeded by
// (seed, trial) only.
Robot make_plant(const Robot& nominal, const PlantSpec& spec, std::uint64_t seed, long trial);

struct Interval {
  double lo = 0, hi = 1;
};
// Wilson score interval for a binomial proportion (z = 1.96: 95 %).
Interval wilson_interval(long successes, long trials, double z = 1.959963984540054);

struct TrialsSummary {
  long trials = 0, successes = 0;
  double rate = 0;
  Interval ci;
  std::array<long, 7> failures{};  // count per SimFailure (index = enum value)
  std::vector<SimReport> reports;  // one per trial, in trial order
  std::vector<DynamicParams> plant_dynamics;  // the plant of each trial
  std::vector<Geometry> plant_geometry;
  double seconds = 0;              // wall time
};
// The bounds of a Monte Carlo: 1..10^6 trials on jobs ≥ 1 threads (fields "trials", "jobs").
inline constexpr long kMaxTrials = 1000000;
Result<void, SimError> validate_trials(long trials, int jobs);

// Runs `trials` (1..10^6) replays on plants make_plant(model, spec, seed, i), i = 0..trials-1, on
// `jobs` threads (≥ 1). Results are identical for any `jobs`. Refused (bad_option) for options that
// validate() refuses or counts out of range.
Result<TrialsSummary, SimError> run_trials(const Robot& model, const PlantSpec& spec, const ReferenceTrajectory& ref,
                                           const SimOptions& options, long trials, std::uint64_t seed, int jobs);

}  // namespace fivebar
