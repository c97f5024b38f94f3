// True plants for the simulator (nominal, scaled by factors, or drawn from the identification
// uncertainty) and the Monte Carlo over sampled plants, deterministic for a seed whatever the
// number of worker threads.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fivebar/model/progress.hpp>
#include <fivebar/model/result.hpp>
#include <fivebar/sim/simulate.hpp>

namespace fivebar {

// How close to a real robot the replay is (README "Plant profiles"): `ideal` is the identified model
// with perfect sensing; `realistic` is exact Coulomb friction with stiction, a typical incremental
// encoder, a one-period computation delay and velocity noise (realistic_profile below).
enum class PlantProfile { ideal, realistic };
inline const char* to_string(PlantProfile p) { return p == PlantProfile::ideal ? "ideal" : "realistic"; }
std::optional<PlantProfile> parse_plant_profile(std::string_view s);
// The realistic profile's values, each with its source in README "Plant profiles".
struct RealisticProfile {
  FrictionModel friction = FrictionModel::coulomb;         // exact Coulomb + stiction at the robot file's breakaway
  double encoder_resolution = 6.283185307179586 / 16384;  // rad: 4096-line encoder, x4 quadrature, on the joint
  bool delay = true;                                      // one control period of computation
  double velocity_noise = 0.01;                           // rad/s, σ on each measured velocity
};
// o with the profile's plant and sensing (ideal: unchanged).
SimOptions with_profile(SimOptions o, PlantProfile p);

struct PlantSpec {
  enum class Kind { nominal, scaled, sampled, box };
  Kind kind = Kind::nominal;
  PlantProfile profile = PlantProfile::ideal;  // "realistic+..." in the text
  DynamicParams factors{1, 1, 1, 1, 1, 1, 1};  // scaled: multiplies each nominal parameter
  // box: relative half-widths e of a box of systematic errors, factor 1 ± e. The names given are
  // its groups (zz, fs, fv move both joints together); trials 0 .. 2^groups - 1 are its corners
  // (bit g of the trial: + for group g), later trials uniform inside (README "Robust crossings").
  DynamicParams errors{0, 0, 0, 0, 0, 0, 0};
  std::array<int, 7> group{-1, -1, -1, -1, -1, -1, -1};  // m3, zz1, zz2, fs1, fs2, fv1, fv2 -> group, -1: exact
  int groups = 0;
  long corners() const { return kind == Kind::box ? 1L << groups : 0; }
  std::string text = "nominal";                // as given
};
inline const char* to_string(PlantSpec::Kind k) {
  switch (k) {
    case PlantSpec::Kind::nominal: return "nominal";
    case PlantSpec::Kind::scaled: return "scaled";
    case PlantSpec::Kind::sampled: return "sampled";
    case PlantSpec::Kind::box: return "box";
  }
  return "?";
}
// "nominal", "sampled", "scaled:NAME=F,..." or "box:NAME=E,..." with NAME in m3, zz1, zz2, fs1,
// fs2, fv1, fv2 and zz, fs, fv for both joints; F a finite factor > 0, E a relative error in
// [0, 0.5]; each may be prefixed by "realistic+" ("realistic" alone: realistic+nominal). Errors
// (bad_option, field "PlantSpec") name the entry and why.
Result<PlantSpec, SimError> parse_plant_spec(const std::string& text);

// The true robot of trial `trial`. sampled: every dynamic parameter ~ N(value, uncertainty), every
// length ~ N(value, precision) and the breakaway torques and Stribeck velocity of the friction
// section ~ N(value, uncertainty) (breakaway kept ≥ fs), each truncated at 3σ, from a generator
// seeded by (seed, trial) only. scaled: fs factors scale the breakaway torques too. box: corner
// `trial` (< spec.corners(), the same for every seed), else factors 1 + e u with u uniform in
// [-1, 1] per group, from (seed, trial); fs factors scale the breakaway torques too.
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
  std::array<long, kVerdictParts> passed{};   // trials that passed each VerdictPart
  std::array<Interval, kVerdictParts> part_ci{};  // their Wilson 95 % intervals
  // The crossing monitor against the plant (README "Crossing monitor"): per passage, decisions
  // that match the plant, that do not (wrong), ambiguous; per trial, failed crossings (the crossed
  // part failed in a run that went to its end) without an alarm (missed), alarms on trials that
  // crossed as planned (false).
  struct MonitorCounts {
    long passages = 0, correct = 0, wrong = 0, ambiguous = 0;
    long failed_trials = 0, missed_failures = 0, crossed_trials = 0, false_alarms = 0, alarms = 0;
    Interval wrong_ci, missed_ci, false_alarm_ci, ambiguous_ci;
    double max_latency = 0;  // s, decision after the plant's closest approach, over the passages
  } monitor;
  // The plants' energy accounts (engine.hpp): trials whose kinetic energy jumped at an instant
  // (0 for a sound plant) and the largest |work–energy residual| relative to the work done.
  struct EnergyCounts {
    long audited = 0, with_jumps = 0;
    double max_relative_residual = 0;  // of max(|residual at the end|, max_residual)
    long unresolved_steps = 0;         // over all trials (EnergyAudit::unresolved_steps)
  } energy;
  std::vector<SimReport> reports;  // one per trial, in trial order
  std::vector<DynamicParams> plant_dynamics;  // the plant of each trial
  std::vector<Geometry> plant_geometry;
  double seconds = 0;              // wall time
};
// The bounds of a Monte Carlo: 1..10^6 trials on jobs ≥ 1 threads (fields "trials", "jobs").
inline constexpr long kMaxTrials = 1000000;
Result<void, SimError> validate_trials(long trials, int jobs);

// The options of trial `trial` of a Monte Carlo: its own velocity-noise stream (noise_seed), the
// same whether it runs in run_trials() or alone (fivebar-sim --trial I).
SimOptions trial_options(const SimOptions& options, std::uint64_t seed, long trial);

// Trials finished so far (in any order) and how many of them were validated.
struct TrialsProgress {
  long done = 0, total = 0, successes = 0;
  double seconds = 0;  // wall time so far
};

// Runs `trials` (1..10^6) replays on plants make_plant(model, spec, seed, i), i = 0..trials-1, on
// `jobs` threads (≥ 1). Results are identical for any `jobs` and with or without `progress`
// (model/progress.hpp; called between the calling thread's own trials). Refused (bad_option) for
// options that validate() refuses or counts out of range.
Result<TrialsSummary, SimError> run_trials(const Robot& model, const PlantSpec& spec, const ReferenceTrajectory& ref,
                                           const SimOptions& options, long trials, std::uint64_t seed, int jobs,
                                           const ProgressCallback<TrialsProgress>& progress = {});

}  // namespace fivebar
