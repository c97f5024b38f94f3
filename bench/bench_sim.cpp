// Hot paths of the simulator (bench/README.md has the figures).
#include <benchmark/benchmark.h>

#include <vector>

#include <fivebar/control/monitor.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/trials.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

namespace {
using bench::bundled;
}  // namespace

// One control step of the multi-model law (DKM, A, B, J, J̇, eq. 11, eq. 15), far from the locus.
static void BM_CtcStep(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  Sample s;
  sample_at(r, p.trajectory, 0.2, s);
  const CtcLaw law(r, ctc_options(r, ControllerKind::multi_model));
  CtcMeasurement m{s.q + Vec2(1e-4, -1e-4), s.qd};
  for (auto _ : st) {
    const CtcCommand c = law.step({s.x, s.q, s.qd, s.qdd}, m);
    benchmark::DoNotOptimize(c);
    m.q.x() += 1e-15;
  }
}
BENCHMARK(BM_CtcStep);

// One RK4 step of the task-space plant (four evaluations).
// One sensing step of the crossing monitor (control/monitor.hpp) on the bundled example's joints
// at 1 kHz, cycling through the whole trajectory (passage included). Target: ≤ 50 ns.
static void BM_MonitorUpdate(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  std::vector<Vec2> qs;
  for (int k = 0; k <= 1000; ++k) {
    Sample s;
    sample_at(r, p.trajectory, k / 1000.0, s);
    qs.push_back(s.q);
  }
  CrossingMonitor m(r.geometry);
  m.reset(p.trajectory.crossing.start_assembly);
  size_t i = 0;
  double t = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.update(qs[i], t));
    t += 1e-3;
    if (++i == qs.size()) i = 0, m.reset(p.trajectory.crossing.start_assembly);
  }
}
BENCHMARK(BM_MonitorUpdate);

// The same with the dynamic check (MonitorOptions::verify, as fivebar-sim runs it): the plan's
// feedforward torques as the applied torque; identification and checks every Arg-th reading.
static void BM_MonitorUpdateChecked(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  std::vector<Vec2> qs, taus;
  for (int k = 0; k <= 1000; ++k) {
    Sample s;
    sample_at(r, p.trajectory, k / 1000.0, s);
    qs.push_back(s.q), taus.push_back(s.tau);
  }
  MonitorOptions mo = sim_options(r).monitor;
  mo.verify_every = static_cast<int>(st.range(0));
  CrossingMonitor m(r.geometry, mo);
  m.reset(p.trajectory.crossing.start_assembly);
  size_t i = 0;
  double t = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.update(qs[i], t, taus[i]));
    t += 1e-3;
    if (++i == qs.size()) i = 0, m.reset(p.trajectory.crossing.start_assembly);
  }
}
BENCHMARK(BM_MonitorUpdateChecked)->Arg(8)->Arg(16)->Arg(20)->Arg(24);

static void BM_PlantRk4Step(benchmark::State& st) {
  const Robot r = bundled();
  const Plant plant(r, r.control.coulomb_smoothing);
  PlantState s{Vec2(0.02, 0.15), Vec2(0.1, -0.2)};
  const Vec2 tau(1.0, -2.0);
  for (auto _ : st) {
    PlantState x = s;
    plant.step(x, tau, 1e-3);
    benchmark::DoNotOptimize(x);
    s.x.x() += 1e-15;
  }
}
BENCHMARK(BM_PlantRk4Step);

// The target: one 1.5 s replay (1 s trajectory + 0.5 s hold) at default fidelity
// (1 kHz sensing, 250 Hz control, RK4 at 1 ms), multi-model law, nominal plant: ≤ 1.5 ms.
static void BM_Replay1500ms(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const SimOptions o = sim_options(r);
  for (auto _ : st) {
    const SimReport rep = bench::replay(r, r, ref, o);
    benchmark::DoNotOptimize(rep);
  }
}
BENCHMARK(BM_Replay1500ms)->Unit(benchmark::kMillisecond);

// The same replay on the realistic profile (exact stiction with located switches, quantised
// encoders, delay, velocity noise): issue 13's target ≤ 3 ms per simulated second.
static void BM_Replay1500msRealistic(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const SimOptions o = with_profile(sim_options(r), PlantProfile::realistic);
  for (auto _ : st) {
    const SimReport rep = bench::replay(r, r, ref, o);
    benchmark::DoNotOptimize(rep);
  }
}
BENCHMARK(BM_Replay1500msRealistic)->Unit(benchmark::kMillisecond);

// --trials 1000 over sampled plants on 2 threads: ≤ 1.5 s.
static void BM_Trials1000Jobs2(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const SimOptions o = sim_options(r);
  const PlantSpec spec = parse_plant_spec("sampled").value;
  for (auto _ : st) {
    const TrialsSummary t = bench::trials_of(r, spec, ref, o, 1000, 1, static_cast<int>(st.range(0)));
    benchmark::DoNotOptimize(t.successes);
  }
}
BENCHMARK(BM_Trials1000Jobs2)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// The same on the realistic profile (exact stiction with jointly chosen modes, encoders, delay,
// noise; issue 28's target ≤ 0.8 s on 2 threads).
static void BM_Trials1000Realistic(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const SimOptions o = with_profile(sim_options(r), PlantProfile::realistic);
  const PlantSpec spec = parse_plant_spec("sampled").value;
  for (auto _ : st) {
    const TrialsSummary t = bench::trials_of(r, spec, ref, o, 1000, 1, static_cast<int>(st.range(0)));
    benchmark::DoNotOptimize(t.successes);
  }
}
BENCHMARK(BM_Trials1000Realistic)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// The same with a progress callback (fivebar-sim's, minus the printing): costs nothing measurable.
static void BM_Trials1000Progress(benchmark::State& st) {
  const Robot r = bundled();
  const Plan p = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const SimOptions o = sim_options(r);
  const PlantSpec spec = parse_plant_spec("sampled").value;
  long calls = 0;
  const ProgressCallback<TrialsProgress> cb{[&](const TrialsProgress&) { ++calls; }, 0.2};
  for (auto _ : st) {
    const TrialsSummary t = bench::checked(run_trials(r, spec, ref, o, 1000, 1, static_cast<int>(st.range(0)), cb));
    benchmark::DoNotOptimize(t.successes);
  }
  st.counters["calls"] = static_cast<double>(calls);
}
BENCHMARK(BM_Trials1000Progress)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
