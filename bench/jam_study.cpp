// The dead-centre jam against the joints' speed at the crossing (docs/simulation.md "What the simulator
// shows"): the sim study's 50 random crossings (seed 7) under the multi-model law on the native
// plant with exact Coulomb friction, 100 sampled plants each (seed 1), and min(|q̇1|, |q̇2|) of the
// plan at t_s. A run counts as stuck as in sim_study (bench::stuck_on_set: inaccurate with the
// distal links aligned at the end). Not a benchmark. Usage: jam_study [N=50] [PLANTS=100]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fivebar/planner/generate.hpp>
#include <fivebar/sim/trials.hpp>
#include <fivebar/trajectory/trajectory.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 50, plants = argc > 2 ? std::atol(argv[2]) : 100;
  const Robot r = bench::bundled();
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  SimOptions o = sim_options(r);
  o.plant_friction = FrictionModel::coulomb;
  const double edges[] = {0.0, 0.2, 0.45, INFINITY};  // rad/s
  long crossings[3] = {}, runs[3] = {}, stuck[3] = {}, jamming[3] = {};
  long with_jumps = 0, unresolved = 0, audited = 0;
  double residual = 0;
  std::printf("| crossing | t_s (s) | q̇1, q̇2 at t_s (rad/s) | stuck of %ld |\n|---|---|---|---|\n", plants);
  for (const PlanRequest& rq : generate_problems(r, n, 7)) {
    const Plan p = bench::checked(plan(r, rq));
    Sample s;
    sample_at(r, p.trajectory, p.trajectory.poly.ts, s);
    const TrialsSummary t = bench::trials_of(r, sampled, ReferenceTrajectory::from_trajectory(p.trajectory), o, plants, 1, 2);
    long k = 0;
    for (const SimReport& rep : t.reports) k += bench::stuck_on_set(rep);
    with_jumps += t.energy.with_jumps, unresolved += t.energy.unresolved_steps, audited += t.energy.audited;
    residual = std::max(residual, t.energy.max_relative_residual);
    const double v = std::min(std::abs(s.qd.x()), std::abs(s.qd.y()));
    const int b = v < edges[1] ? 0 : v < edges[2] ? 1 : 2;
    ++crossings[b], runs[b] += t.trials, stuck[b] += k, jamming[b] += 10 * k >= t.trials;
    std::printf("| %.3g, %.3g | %.3f | %.3f, %.3f | %ld |\n", rq.start.x(), rq.start.y(), p.trajectory.poly.ts, s.qd.x(), s.qd.y(), k);
  }
  std::printf("\n| slowest joint speed at t_s | crossings | stuck runs | crossings with ≥ 10 %% stuck |\n|---|---|---|---|\n");
  for (int b = 0; b < 3; ++b)
    std::printf("| [%g, %g) rad/s | %ld | %ld of %ld | %ld |\n", edges[b], edges[b + 1], crossings[b], stuck[b], runs[b], jamming[b]);
  std::printf("\nEnergy accounts: %ld of %ld runs with a jump, %ld unresolved steps, balance within %.2g of the work\n",
              with_jumps, audited, unresolved, residual);
  return 0;
}
