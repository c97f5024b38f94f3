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
// The studies' proxy for a run stuck at the singular set (README "What the simulator shows"):
// inaccurate after over 0.25 s in the reduced model, where a planned crossing spends ~0.06 s.
inline bool stuck_on_set(const SimReport& r) { return r.failure == SimFailure::final_error && r.time_reduced > 0.25; }
inline TrialsSummary trials_of(const Robot& model, const PlantSpec& spec, const ReferenceTrajectory& ref,
                               const SimOptions& o, long n, std::uint64_t seed, int jobs) {
  return checked(run_trials(model, spec, ref, o, n, seed, jobs));
}

}  // namespace fivebar::bench
