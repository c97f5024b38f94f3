// The bundled robot and checked replays for the benchmarks and studies (a refusal aborts: the
// inputs here are fixed and valid).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fivebar/io/robot_file.hpp>
#include <fivebar/sim/trials.hpp>

namespace fivebar::bench {

template <class T, class K>
T checked(Result<T, K> r) {
  if (!r.ok()) {
    std::fprintf(stderr, "bench: %s: %s\n", r.error.field.c_str(), r.error.message.c_str());
    std::exit(2);
  }
  return std::move(r.value);
}
inline Robot bundled() { return checked(io::load_robot(checked(io::default_robot_path()))); }
inline SimReport replay(const Robot& model, const Robot& truth, const ReferenceTrajectory& ref, const SimOptions& o,
                        std::vector<SimLogRow>* log = nullptr) {
  return checked(simulate(model, truth, ref, o, log));
}
// A run that ended stopped on the singular set (docs/simulation.md "What the simulator shows"):
// inaccurate, with the distal links within about 0.02 rad of alignment at the end (alignment
// margin l2 + l3 − |BD| ≈ l2 l3 δ² / (2 (l2 + l3)) < 2e-5 m on the bundled robot), the measure of
// tests/independent_plant.hpp. (Until issue 28 the studies used a proxy: inaccurate after over
// 0.25 s in the reduced model.)
inline bool stuck_on_set(const SimReport& r) { return r.failure == SimFailure::final_error && r.final_alignment < 2e-5; }
inline TrialsSummary trials_of(const Robot& model, const PlantSpec& spec, const ReferenceTrajectory& ref,
                               const SimOptions& o, long n, std::uint64_t seed, int jobs) {
  return checked(run_trials(model, spec, ref, o, n, seed, jobs));
}

}  // namespace fivebar::bench
