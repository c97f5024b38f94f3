// One robust design of the bundled example (README "Robust crossings", issue target: <= 60 s on 2
// cores with N = 200 in-sample plants): the default options (150 candidates at most, 60 s budget),
// under the sampled and the +10/+5 % box errors, then its certification on 1000 fresh plants. Wall
// time (UseRealTime); the counters say how many candidates ran and whether the search converged.
#include <benchmark/benchmark.h>

#include <fivebar/pipeline/robust.hpp>
#include "bench/bench_support.hpp"

using namespace fivebar;

static void BM_RobustDesign(benchmark::State& state) {
  const Robot robot = bench::bundled();
  pipeline::RobustOptions o;
  o.plants = bench::checked(parse_plant_spec(state.range(0) == 0 ? "sampled" : "box:m3=0.10,zz=0.05,fs=0.05,fv=0.05"));
  o.jobs = 2;
  pipeline::RobustSummary s;
  for (auto _ : state) s = bench::checked(pipeline::design_robust(robot, PlanRequest{}, {}, o)).summary;
  state.counters["candidates"] = s.evaluations;
  state.counters["search_s"] = s.seconds;
  state.counters["certify_s"] = s.certify_seconds;
  state.counters["converged"] = s.converged;
  state.counters["improved"] = s.improved;
}
BENCHMARK(BM_RobustDesign)->Arg(0)->Arg(1)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
