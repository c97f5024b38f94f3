// The dynamic check's residual ratios and its revision level (README "Crossing monitor"): the
// monitor study's crossings (the bundled example and N generated of SEED) under the single-model
// law with ideal sensing on PLANTS sampled plants each. Prints the ratios of the kinematic first
// decisions, and for each revision level the runs' missed failures and false alarms. The default
// level (MonitorOptions::verify_ratio) was chosen with SEED 2027; the README reports 2026.
// Not a benchmark. Usage: monitor_ratios [N=50] [PLANTS=20] [SEED=2026] [VERIFY_EVERY, default
// MonitorOptions::verify_every]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fivebar/io/robot_file.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/trials.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 50, plants = argc > 2 ? std::atol(argv[2]) : 20;
  const unsigned long seed = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 2026;
  const Robot robot = bench::bundled();  // exits with the reason when the robot file is not found
  std::vector<PlanRequest> problems = generate_problems(robot, n, seed);
  problems.insert(problems.begin(), PlanRequest{});
  std::vector<ReferenceTrajectory> refs;
  for (const PlanRequest& rq : problems)
    if (const Result<Plan, PlanFailure> p = plan(robot, rq); p.ok()) refs.push_back(ReferenceTrajectory::from_trajectory(p.value.trajectory));
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  SimOptions base = sim_options(robot, ControllerKind::single_model);
  if (argc > 4) base.monitor.verify_every = std::atoi(argv[4]);
  std::printf("%zu crossings (the bundled example and %ld generated, seed %lu), %ld sampled plants each; verify_every %d\n",
              refs.size(), n, seed, plants, base.monitor.verify_every);
  // The monitor study's plants and noise streams (bench/monitor_study.cpp).
  auto each_run = [&](const SimOptions& o, auto&& f) {
    for (size_t i = 0; i < refs.size(); ++i)
      for (long k = 0; k < plants; ++k)
        if (const Result<SimReport, SimError> r = simulate(robot, make_plant(robot, sampled, 7 + i, k), refs[i], trial_options(o, 7 + i, k));
            r.ok())
          f(r.value);
  };
  // Ratios of the kinematic first decisions: failures decided crossed, and right decisions.
  std::vector<double> failed, right;
  long failed_all = 0, right_all = 0, passages = 0;
  each_run(base, [&](const SimReport& r) {
    for (const SimReport::MonitorRecord& m : r.passages) {
      ++passages;
      const bool crossed = m.plant_before != m.plant_after;
      const PassageOutcome first = m.passage.first_outcome;
      if (first == PassageOutcome::ambiguous) continue;
      if (!crossed && first == PassageOutcome::crossed) {
        ++failed_all;
        if (m.passage.residual_ratio > 0) failed.push_back(m.passage.residual_ratio);
      } else if ((first == PassageOutcome::crossed) == crossed) {
        ++right_all;
        if (m.passage.residual_ratio > 0) right.push_back(m.passage.residual_ratio);
      }
    }
  });
  std::sort(failed.begin(), failed.end()), std::sort(right.begin(), right.end());
  auto q = [](const std::vector<double>& v, double f) { return v.empty() ? 0.0 : v[std::min(v.size() - 1, size_t(f * v.size()))]; };
  std::printf("%ld passages at level %g\n", passages, base.monitor.verify_ratio);
  std::printf("turn-backs first decided crossed: %ld, checked %zu; ratio deciles 10/25/50 %%: %.3g %.3g %.3g\n", failed_all,
              failed.size(), q(failed, 0.1), q(failed, 0.25), q(failed, 0.5));
  std::printf("right first decisions: %ld, checked %zu; ratio 90th/99th percentile %.3g %.3g, largest %.3g\n", right_all, right.size(),
              q(right, 0.9), q(right, 0.99), right.empty() ? 0.0 : right.back());
  // What each level does to the runs (a revision changes the tracked mode, so later passages too).
  std::printf("| revision level | failed runs | missed (no alarm) | runs that crossed | false alarms |\n|---|---|---|---|---|\n");
  for (double level : {1.2, 1.5, 2.0, 3.0, 5.0, 10.0}) {
    SimOptions o = base;
    o.monitor.verify_ratio = level;
    long runs_failed = 0, missed = 0, crossed = 0, false_alarms = 0;
    each_run(o, [&](const SimReport& r) {
      const bool f = !r.crossed && r.stop_time < 0;  // as bench/monitor_study.cpp counts them
      runs_failed += f, missed += f && !r.alarm, crossed += r.crossed, false_alarms += r.crossed && r.alarm;
    });
    std::printf("| %g | %ld | %ld | %ld | %ld |\n", level, runs_failed, missed, crossed, false_alarms);
  }
  return 0;
}
