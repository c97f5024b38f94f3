// Optimised crossings (README "Optimised crossings") on the bundled example: whole optimize() calls (closed-form start,
// solves, 10 kHz validation, closed-form comparison). Counters: solver iterations and objective
// evaluations per call. Figures in bench/README.md.
#include <benchmark/benchmark.h>

#include <fivebar/problems/optimize.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;
using namespace fivebar::problems;

namespace {
void run(benchmark::State& st, Objective o, Solver s, const Limits& limits = {}) {
  Robot r = bench::bundled();
  r.limits = limits;
  OptimizeOptions opt;
  opt.objective = o;
  opt.solver = s;
  Result<Optimized, OptimizeFailure> res;
  for (auto _ : st) {
    res = optimize(r, PlanRequest{}, opt);
    benchmark::DoNotOptimize(res.value.plan.trajectory.poly.cx.data());
  }
  if (!res.ok()) st.SkipWithError(res.value.summary.message.c_str());
  st.counters["iterations"] = res.value.summary.iterations;
  st.counters["evaluations"] = res.value.summary.evaluations;
  st.counters["solves"] = res.value.summary.solves;
  st.counters["objective"] = res.value.summary.objective_final;
  if (!limits.any()) return;
  const OptimizeSummary& sm = res.value.summary;
  st.counters["peak_qd"] = sm.peak_qd.maxCoeff();
  st.counters["peak_qdd"] = sm.peak_qdd.maxCoeff();
}

// Time-optimal under velocity and acceleration limits (docs/limits.md): round values below the
// unconstrained time optimum's peaks (|q̇| 2.54, 2.56 rad/s; |q̈| 135, 101 rad/s²).
Limits velocity_and_acceleration() {
  Limits l;
  l.joint_velocity = {2.0, 2.0};
  l.joint_acceleration = {80.0, 80.0};
  return l;
}
}  // namespace

static void BM_OptimizeTorqueIpopt(benchmark::State& st) { run(st, Objective::torque, Solver::ipopt); }
static void BM_OptimizeTorqueNlopt(benchmark::State& st) { run(st, Objective::torque, Solver::nlopt); }
static void BM_OptimizePeakIpopt(benchmark::State& st) { run(st, Objective::peak, Solver::ipopt); }
static void BM_OptimizePeakNlopt(benchmark::State& st) { run(st, Objective::peak, Solver::nlopt); }
static void BM_OptimizeTimeIpopt(benchmark::State& st) { run(st, Objective::time, Solver::ipopt); }
static void BM_OptimizeTimeNlopt(benchmark::State& st) { run(st, Objective::time, Solver::nlopt); }
static void BM_OptimizeTimeLimits(benchmark::State& st) {
  run(st, Objective::time, Solver::ipopt, velocity_and_acceleration());
}
BENCHMARK(BM_OptimizeTorqueIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizeTorqueNlopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizePeakIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizePeakNlopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizeTimeIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizeTimeNlopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizeTimeLimits)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
