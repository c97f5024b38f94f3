// The dynamic check's residual ratios (README "Crossing monitor"): the monitor study's crossings
// (the bundled example and N generated, seed 2026) under the single-model law with ideal sensing
// on PLANTS sampled plants each, and how many failures and right decisions each revision level
// would revise. Not a benchmark. Usage: monitor_ratios [N=50] [PLANTS=20] [VERIFY_EVERY=16]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fivebar/io/robot_file.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/trials.hpp>

using namespace fivebar;

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 50, plants = argc > 2 ? std::atol(argv[2]) : 20;
  const Robot robot = io::load_robot(io::default_robot_path().value).value;
  std::vector<PlanRequest> problems = generate_problems(robot, n, 2026);
  problems.insert(problems.begin(), PlanRequest{});
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  SimOptions o = sim_options(robot, ControllerKind::single_model);
  if (argc > 3) o.monitor.verify_every = std::atoi(argv[3]);
  // Ratios of the kinematic first decisions: failures decided crossed, and right decisions.
  std::vector<double> failed, right;
  long failed_all = 0, right_all = 0, passages = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    const Result<Plan, PlanFailure> p = plan(robot, problems[i]);
    if (!p.ok()) continue;
    const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.value.trajectory);
    for (long k = 0; k < plants; ++k) {  // the monitor study's plants and noise streams
      const Robot plant = make_plant(robot, sampled, 7 + i, k);
      const Result<SimReport, SimError> r = simulate(robot, plant, ref, trial_options(o, 7 + i, k));
      if (!r.ok()) continue;
      for (const SimReport::MonitorRecord& m : r.value.passages) {
        ++passages;
        const bool crossed = m.plant_before != m.plant_after;
        const PassageOutcome first = m.passage.first_outcome;
        if (first == PassageOutcome::ambiguous) continue;
        const bool first_right = (first == PassageOutcome::crossed) == crossed;
        if (!crossed && first == PassageOutcome::crossed) {
          ++failed_all;
          if (m.passage.residual_ratio > 0) failed.push_back(m.passage.residual_ratio);
        } else if (first_right) {
          ++right_all;
          if (m.passage.residual_ratio > 0) right.push_back(m.passage.residual_ratio);
        }
      }
    }
  }
  std::sort(failed.begin(), failed.end()), std::sort(right.begin(), right.end());
  auto q = [](const std::vector<double>& v, double f) { return v.empty() ? 0.0 : v[std::min(v.size() - 1, size_t(f * v.size()))]; };
  std::printf("%ld passages, verify_every %d\n", passages, o.monitor.verify_every);
  std::printf("turn-backs first decided crossed: %ld, checked %zu; ratio deciles 10/25/50 %%: %.3g %.3g %.3g\n", failed_all,
              failed.size(), q(failed, 0.1), q(failed, 0.25), q(failed, 0.5));
  std::printf("right first decisions: %ld, checked %zu; ratio 90th percentile %.3g, largest %.3g\n", right_all, right.size(),
              q(right, 0.9), right.empty() ? 0.0 : right.back());
  std::printf("| revision level | failures revised | right decisions revised |\n|---|---|---|\n");
  for (double level : {1.5, 2.0, 3.0, 5.0, 10.0}) {
    const long f = failed.end() - std::upper_bound(failed.begin(), failed.end(), level);
    const long w = right.end() - std::upper_bound(right.begin(), right.end(), level);
    std::printf("| %g | %ld of %ld | %ld |\n", level, f, failed_all, w);
  }
  return 0;
}
