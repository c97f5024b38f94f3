// The MuJoCo engine's cost (docs/mujoco.md has the figures). Built with FIVEBAR_WITH_MUJOCO only.
#include <benchmark/benchmark.h>

#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/mujoco.hpp>
#include <fivebar/sim/simulate.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

namespace {
using bench::bundled;
using bench::checked;

Robot without_coulomb(Robot r) {
  r.dynamics.fs1 = r.dynamics.fs2 = 0;
  return r;
}

// One 1.5 s replay (1 s trajectory + 0.5 s hold) of the bundled crossing, multi-model law, nominal
// plant, on `engine`: the time per simulated second is this / 1.5.
void replay_on(benchmark::State& st, const Robot& r, PlantEngine& engine) {
  const Plan p = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  SimOptions o = sim_options(r);
  o.plant_friction_smoothing = 0;  // what the native engines below are built with
  for (auto _ : st) {
    const SimReport rep = checked(simulate(r, r, engine, ref, o));
    benchmark::DoNotOptimize(rep);
  }
}
}  // namespace

// MuJoCo, RK4 at 1e-4 s (15 000 steps), Coulomb as frictionloss.
static void BM_ReplayMujoco(benchmark::State& st) {
  const Robot r = bundled();
  std::unique_ptr<PlantEngine> e = checked(make_mujoco_engine(r));
  replay_on(st, r, *e);
}
BENCHMARK(BM_ReplayMujoco)->Unit(benchmark::kMillisecond);

// MuJoCo without Coulomb friction (no frictionloss rows in the constraint solver).
static void BM_ReplayMujocoFs0(benchmark::State& st) {
  const Robot r = without_coulomb(bundled());
  std::unique_ptr<PlantEngine> e = checked(make_mujoco_engine(r));
  replay_on(st, r, *e);
}
BENCHMARK(BM_ReplayMujocoFs0)->Unit(benchmark::kMillisecond);

// The native plant on the same physics: exact Coulomb with stiction at fs (MuJoCo's frictionloss),
// 1 ms RK4 steps between located stick-slip switches, and fs = 0 at the default 1 substep.
static void BM_ReplayNativeExactSign(benchmark::State& st) {
  Robot r = bundled();
  r.friction = FrictionParams{};  // breakaway = fs
  NativeEngine e(r, plant_friction(r, FrictionModel::coulomb, 0.0), 1);
  replay_on(st, r, e);
}
BENCHMARK(BM_ReplayNativeExactSign)->Unit(benchmark::kMillisecond);
static void BM_ReplayNativeFs0(benchmark::State& st) {
  const Robot r = without_coulomb(bundled());
  NativeEngine e(r, 0.0, 1);
  replay_on(st, r, e);
}
BENCHMARK(BM_ReplayNativeFs0)->Unit(benchmark::kMillisecond);
