// Hot paths of the model and the planner (bench/README.md has the figures).
#include <benchmark/benchmark.h>

#include <fivebar/model/dynamics.hpp>
#include <fivebar/planner/chain.hpp>
#include <fivebar/planner/plan.hpp>

using namespace fivebar;

namespace {
Robot ifma() {
  Robot r;
  r.geometry = Geometry{0.2822, 0.2130, 0.1888, 0.1878, 0.2130};
  r.dynamics = DynamicParams{0.40, 1.83e-2, 1.96e-2, 2.94, 2.95, 6.76, 6.75};
  return r;
}
PlanRequest example() {
  PlanRequest rq;
  rq.start = Vec2(0.1, 0.3);
  rq.singular = Vec2(0.0553109645, 0.2);
  rq.end = Vec2(0.0, 0.1);
  return rq;
}
}  // namespace

// IKM + A, B, K (inside joint_motion) + full inverse dynamics for one sample (target ≤ 200 ns).
static void BM_SampleInverseDynamics(benchmark::State& st) {
  const Robot r = ifma();
  Vec2 c(0.02, 0.12);
  const Vec2 v(0.2, -0.3), acc(1.5, 2.5);
  for (auto _ : st) {
    const IkmResult ik = inverse_kinematics(r.geometry, r.working_mode, c);
    const Mat2 a = matrix_a(ik.pose);
    const Vec2 b = matrix_b(r.geometry, ik.pose);
    const JointMotion jm = joint_motion(r.geometry, ik.pose, v, acc);  // K v and the derivative of A v = B qd
    Vec2 tau;
    inverse_dynamics_full(r.dynamics, a, b, jm.qd, jm.qdd, acc, 0.05, 30.0, tau);
    benchmark::DoNotOptimize(tau);
    c.x() += 1e-12;  // defeat hoisting
  }
}
BENCHMARK(BM_SampleInverseDynamics);

// Task-space forward model with its kinematics (one RK4 stage of the simulator).
static void BM_ForwardDynamicsTask(benchmark::State& st) {
  const Robot r = ifma();
  Vec2 c(0.05, 0.2);
  const Vec2 v(0.2, -0.3), tau(1.0, -2.0);
  for (auto _ : st) {
    const IkmResult ik = inverse_kinematics(r.geometry, r.working_mode, c);
    const Mat2 a = matrix_a(ik.pose);
    const Vec2 b = matrix_b(r.geometry, ik.pose);
    const Mat2 k = matrix_k(a, b);
    const Vec2 qd = k * v;
    const Mat2 kd = matrix_k_dot(b, matrix_a_dot(r.geometry, ik.pose, v, qd), matrix_b_dot(r.geometry, ik.pose, v, qd), k);
    benchmark::DoNotOptimize(forward_dynamics_task(r.dynamics, k, kd, v, tau, 0.05));
    c.x() += 1e-12;
  }
}
BENCHMARK(BM_ForwardDynamicsTask);

// The crossing polynomial solve alone (target ≤ 5 µs).
static void BM_SolveCrossing(benchmark::State& st) {
  CrossingConditions c;
  c.start = Vec2(0.1, 0.3);
  c.singular = Vec2(0.0553109645, 0.2);
  c.end = Vec2(0.0, 0.1);
  for (auto _ : st) benchmark::DoNotOptimize(solve_crossing(c, 8));
}
BENCHMARK(BM_SolveCrossing);

// The same solve with the crossing next to the start (ts/tf = 0.001): the clustered conditions.
static void BM_SolveCrossingEarly(benchmark::State& st) {
  CrossingConditions c;
  c.start = Vec2(0.1, 0.3);
  c.singular = Vec2(0.0553109645, 0.2);
  c.end = Vec2(0.0, 0.1);
  c.ts = 0.001;
  for (auto _ : st) benchmark::DoNotOptimize(solve_crossing(c, 8));
}
BENCHMARK(BM_SolveCrossingEarly);

// Plan + validate (10 kHz grid), no sampling.
static void BM_PlanValidate(benchmark::State& st) {
  const Robot r = ifma();
  const PlanRequest rq = example();
  for (auto _ : st) benchmark::DoNotOptimize(plan(r, rq));
}
BENCHMARK(BM_PlanValidate)->Unit(benchmark::kMicrosecond);

// The same with motion limits (README "Limits"), each active on the 10 kHz grid (issue 17): arg 0
// every limit, 1 joint velocity, 2 joint acceleration, 3 joint range, 4 task speed.
static void BM_PlanValidateLimits(benchmark::State& st) {
  Robot r = ifma();
  const long which = st.range(0);
  if (which == 0 || which == 1) r.limits.joint_velocity = {3.0, 3.0};
  if (which == 0 || which == 2) r.limits.joint_acceleration = {50.0, 50.0};
  if (which == 0 || which == 3) r.limits.joint_min = {0.0, -1.0}, r.limits.joint_max = {3.0, 2.0};
  if (which == 0 || which == 4) r.limits.task_speed = 1.0;
  const PlanRequest rq = example();
  if (!plan(r, rq).ok()) st.SkipWithError("the bench's limits refuse the example");
  for (auto _ : st) benchmark::DoNotOptimize(plan(r, rq));
}
BENCHMARK(BM_PlanValidateLimits)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

// A chain of two crossings (docs/chains.md's cycle, 2 s) with joint velocity and acceleration
// limits checked on each segment's 10 kHz grid (issue 17 target ≤ 1 ms).
static void BM_PlanChain(benchmark::State& st) {
  Robot r = ifma();
  r.limits.joint_velocity = {3.0, 3.0};
  r.limits.joint_acceleration = {50.0, 50.0};
  ChainRequest c;
  c.start = Vec2(0.1, 0.3);
  c.singular = {Vec2(0.0553109645, 0.2), Vec2(0.0, -0.028738366462)};
  c.via = {Vec2(0.0, 0.1)};
  c.end = Vec2(0.0, -0.1);
  c.duration = 2.0;
  const Result<ChainPlan, PlanFailure> p = plan_chain(r, c);
  if (!p.ok() || !p.value.segments[0].check.limits_checked || !p.value.segments[1].check.limits_checked)
    st.SkipWithError("the chain is refused or its limits are not checked");
  for (auto _ : st) benchmark::DoNotOptimize(plan_chain(r, c));
}
BENCHMARK(BM_PlanChain)->Unit(benchmark::kMicrosecond);

// Plan + validate (10 kHz grid) + sample 1 s at 1 kHz with q, qd, qdd and tau (target ≤ 300 µs).
static void BM_PlanValidateSample(benchmark::State& st) {
  const Robot r = ifma();
  const PlanRequest rq = example();
  std::vector<Sample> samples;
  for (auto _ : st) {
    const Result<Plan, PlanFailure> p = plan(r, rq);
    sample(r, p.value.trajectory, 1000.0, samples);
    benchmark::DoNotOptimize(samples.data());
  }
}
BENCHMARK(BM_PlanValidateSample)->Unit(benchmark::kMicrosecond);

// Sampling alone, 1 s at 1 kHz.
static void BM_Sample1kHz(benchmark::State& st) {
  const Robot r = ifma();
  const Result<Plan, PlanFailure> p = plan(r, example());
  std::vector<Sample> samples;
  for (auto _ : st) {
    sample(r, p.value.trajectory, 1000.0, samples);
    benchmark::DoNotOptimize(samples.data());
  }
}
BENCHMARK(BM_Sample1kHz)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
