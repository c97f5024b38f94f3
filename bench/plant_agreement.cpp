// The product's plant against an independent one (issue 28): N generated crossings (seed SEED)
// × PLANTS sampled plants each (seed 1, trials 0..PLANTS-1, as bench/jam_study), exact Coulomb
// friction, the multi-model law (sim_options(robot)), replayed in closed loop on the product's
// NativeEngine and on tests/independent_plant.hpp (full coordinates, Moreau–Jean time stepping
// with bounded friction impulses, step STEP). Prints a markdown table of counts and every run
// where the two disagree (crossed differently, or final errors beyond max(0.5 mm, 20 %)). With
// HALVE = 1 every run is replayed on the independent plant at STEP / 2 as well: the convergence of
// its final errors in the step. Also its energy ledger over all runs (work–energy residual,
// friction power). Not a benchmark. Usage: plant_agreement [N=100] [PLANTS=1] [SEED=7] [STEP=1e-5] [HALVE=1]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fivebar/planner/generate.hpp>
#include <fivebar/sim/trials.hpp>

#include "bench/bench_support.hpp"
#include "tests/independent_plant.hpp"

using namespace fivebar;
using fivebar::independent::Agreement;

namespace {

const char* on_set(const Agreement& a) {
  const bool n = a.native.on_set, i = a.independent.on_set;
  return n && i ? "both" : n ? "native" : i ? "independent" : "neither";
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 100, plants = argc > 2 ? std::atol(argv[2]) : 1;
  const unsigned long long seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 7;
  const double step = argc > 4 ? std::atof(argv[4]) : independent::IndependentPlant::kDefaultStep;
  const bool halve = argc > 5 ? std::atoi(argv[5]) != 0 : true;
  if (n < 1 || plants < 1 || !(step > 0)) {
    std::fprintf(stderr, "usage: plant_agreement [N=100] [PLANTS=1] [SEED=7] [STEP=1e-5] [HALVE=1]\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Robot r = bench::bundled();
  const PlantSpec sampled = bench::checked(parse_plant_spec("sampled"));
  SimOptions o = sim_options(r);
  o.plant_friction = FrictionModel::coulomb;
  long runs = 0, same_crossed = 0, errors_agree = 0, both = 0, crossed[2] = {}, accurate[2] = {}, validated[2] = {},
       on_set_runs[2] = {};
  double seconds[2] = {};
  std::vector<Agreement> disagree;
  std::vector<double> half_error;  // m, the independent plant's final error at STEP / 2, per disagreeing run
  // convergence in the step and the ledger
  long jump_runs[2] = {}, half_same_crossed = 0, half_within_01 = 0, half_within_001 = 0, fallbacks = 0;
  double half_max = 0, max_rel_residual = 0, max_coulomb_power = -INFINITY;
  const std::vector<PlanRequest> problems = generate_problems(r, n, seed);
  for (size_t i = 0; i < problems.size(); ++i) {
    const Plan p = bench::checked(plan(r, problems[i]));
    for (long k = 0; k < plants; ++k) {
      const Robot truth = make_plant(r, sampled, 1, k);
      Agreement a = independent::compare_engines(r, truth, p.trajectory, trial_options(o, 1, k), step);
      a.crossing = static_cast<long>(i), a.plant = k;
      ++runs;
      same_crossed += a.same_crossed();
      errors_agree += a.errors_agree();
      both += a.same_crossed() && a.errors_agree();
      const independent::EngineRun* e[2] = {&a.native, &a.independent};
      for (int j = 0; j < 2; ++j) {
        crossed[j] += e[j]->report.crossed, accurate[j] += e[j]->report.within_tolerance;
        validated[j] += e[j]->report.validated, on_set_runs[j] += e[j]->on_set, seconds[j] += e[j]->seconds;
      }
      const independent::EngineRun& in = a.independent;
      max_rel_residual = std::max(max_rel_residual, std::abs(in.energy_residual) / std::max(1e-9, std::abs(in.actuator_work)));
      max_coulomb_power = std::max(max_coulomb_power, in.max_coulomb_power);
      fallbacks += in.fallbacks;
      jump_runs[0] += a.native.report.energy.jumps > 0, jump_runs[1] += in.report.energy.jumps > 0;
      double he = NAN;
      if (halve) {
        const independent::EngineRun h = independent::replay_independent(
            r, truth, ReferenceTrajectory::from_trajectory(p.trajectory), trial_options(o, 1, k), 0.5 * step);
        he = h.report.final_error;
        const double d = std::abs(he - in.report.final_error);
        half_same_crossed += h.report.crossed == in.report.crossed;
        half_within_01 += d < 0.1e-3, half_within_001 += d < 0.01e-3;
        half_max = std::max(half_max, d);
      }
      if (!a.same_crossed() || !a.errors_agree()) disagree.push_back(a), half_error.push_back(he);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("plant_agreement: %zu crossings (seed %llu) x %ld sampled plants (seed 1), exact Coulomb, multi-model law, "
              "independent step %g s; %.1f s\n\n",
              problems.size(), seed, plants, step, wall);
  std::printf("| | native (product) | independent |\n|---|---|---|\n");
  std::printf("| runs | %ld | %ld |\n", runs, runs);
  std::printf("| crossed | %ld | %ld |\n", crossed[0], crossed[1]);
  std::printf("| accurate (final error <= %.2g mm) | %ld | %ld |\n", o.tolerance * 1e3, accurate[0], accurate[1]);
  std::printf("| validated | %ld | %ld |\n", validated[0], validated[1]);
  std::printf("| ended on the singular set (inaccurate, distal links within %.2g rad) | %ld | %ld |\n",
              independent::kOnSetAngle, on_set_runs[0], on_set_runs[1]);
  std::printf("| replay time (s) | %.1f | %.1f |\n\n", seconds[0], seconds[1]);
  std::printf("| agreement | runs | share |\n|---|---|---|\n");
  std::printf("| same crossing outcome | %ld of %ld | %.1f %% |\n", same_crossed, runs, 100.0 * same_crossed / runs);
  std::printf("| final errors within max(0.5 mm, 20 %%) | %ld of %ld | %.1f %% |\n", errors_agree, runs, 100.0 * errors_agree / runs);
  std::printf("| both | %ld of %ld | %.1f %% |\n\n", both, runs, 100.0 * both / runs);
  if (halve) {
    std::printf("Independent plant, step %g s against %g s: same crossing outcome in %ld of %ld runs, final errors within "
                "0.1 mm in %ld, within 0.01 mm in %ld, largest change %.4f mm.\n",
                step, 0.5 * step, half_same_crossed, runs, half_within_01, half_within_001, half_max * 1e3);
  }
  std::printf("Energy jumps (a step or instant changing the kinetic energy by more than its bound): native in %ld runs, "
              "independent in %ld runs.\n", jump_runs[0], jump_runs[1]);
  std::printf("Independent plant's ledger: largest |KE(end) - KE(0) - actuator work - friction work| / |actuator work| "
              "%.2e, largest Coulomb power of a step %.3g W (<= 0: friction never pushed), %ld steps without a consistent "
              "mode.\n\n",
              max_rel_residual, max_coulomb_power, fallbacks);
  std::printf("Disagreeing runs (%zu):\n\n", disagree.size());
  if (!disagree.empty()) {
    std::printf("| crossing | plant | native error (mm) | independent error (mm) | native crossed | independent crossed | "
                "slower joint at t_s (rad/s) | stopped on the set | native / independent final link angle (rad) | "
                "independent error at STEP / 2 (mm) | native energy jumps (largest, mJ) |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t j = 0; j < disagree.size(); ++j) {
      const Agreement& a = disagree[j];
      const EnergyAudit& ne = a.native.report.energy;
      char jumps[64] = "no account";
      if (ne.available) std::snprintf(jumps, sizeof jumps, "%ld (%.3g)", ne.jumps, ne.max_jump * 1e3);
      std::printf("| p%ld | %ld | %.3f | %.3f | %s | %s | %.3f | %s | %.3g / %.3g | %.3f | %s |\n", a.crossing, a.plant,
                  a.native.report.final_error * 1e3, a.independent.report.final_error * 1e3,
                  a.native.report.crossed ? "yes" : "no", a.independent.report.crossed ? "yes" : "no", a.slow_qd, on_set(a),
                  a.native.final_angle, a.independent.final_angle, half_error[j] * 1e3, jumps);
    }
  }
  return 0;
}
