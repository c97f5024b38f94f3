// Load a robot, plan a crossing, sample it, simulate it, print the verdict (README "Using the
// library"). Usage: plan_and_simulate [ROBOT.yaml]   (default: the bundled IFMA robot)
#include <cstdio>
#include <string>
#include <vector>

#include <fivebar/io/robot_file.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/simulate.hpp>
#include <fivebar/sim/trials.hpp>

using namespace fivebar;

int main(int argc, char** argv) {
  // 1. The robot: every library call returns a Result; a refusal names the field and the reason.
  const Result<std::string, io::IoFailure> path = argc > 1 ? Result<std::string, io::IoFailure>::success(argv[1])
                                                           : io::default_robot_path();
  if (!path.ok()) return std::fprintf(stderr, "%s\n", path.error.message.c_str()), 2;
  const Result<Robot, io::IoFailure> robot = io::load_robot(path.value);
  if (!robot.ok()) return std::fprintf(stderr, "%s\n", robot.error.message.c_str()), 2;
  const Robot& r = robot.value;

  // 2. Plan: start (0.1, 0.3) -> Type 2 locus at (0.0553109645, 0.2) at t_s = 0.5 s -> (0, 0.1) at 1 s.
  PlanRequest request;
  request.start = Vec2(0.1, 0.3);
  request.singular = Vec2(0.0553109645, 0.2);
  request.end = Vec2(0.0, 0.1);
  const Result<Plan, PlanFailure> planned = plan(r, request);
  if (!planned.ok()) {
    std::fprintf(stderr, "%s: %s: %s\n", to_string(planned.error.kind), planned.error.field.c_str(),
                 planned.error.message.c_str());
    return 2;
  }
  const Plan& p = planned.value;
  std::printf("planned: degree %d, crossing at t = %.4f s, assembly %+d -> %+d, max cond(B) %.3g\n", p.request.degree,
              p.check.crossing_time, p.trajectory.crossing.start_assembly, p.trajectory.crossing.end_assembly,
              p.check.max_cond_b);

  // 3. Sample at the control rate: joints, velocities, accelerations, feedforward torque.
  std::vector<Sample> samples;
  sample(r, p.trajectory, r.control.control_rate, samples);
  double peak = 0;
  for (const Sample& s : samples) peak = std::max(peak, s.tau.cwiseAbs().maxCoeff());
  std::printf("sampled: %zu samples at %g Hz, peak |tau| %.3f N·m\n", samples.size(), r.control.control_rate, peak);

  // 4. Replay in closed loop (multi-model CTC) on the nominal plant and on one with model errors.
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(p.trajectory);
  const SimOptions options = sim_options(r);
  const Robot heavier = make_plant(r, parse_plant_spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05").value, 0, 0);
  bool all = true;
  for (const Robot* plant : {&r, &heavier}) {
    const Result<SimReport, SimError> rep = simulate(r, *plant, ref, options);
    if (!rep.ok()) return std::fprintf(stderr, "%s: %s\n", rep.error.field.c_str(), rep.error.message.c_str()), 2;
    const SimReport& v = rep.value;
    std::printf("%s plant: %s (%s), crossings %d of %d, final error %.3f mm, peak |tau| applied %.1f N·m\n",
                plant == &r ? "nominal" : "m3 +10 %", v.validated ? "VALIDATED" : "NOT VALIDATED",
                to_string(v.failure), v.plant_crossings, v.planned_crossings, v.final_error * 1e3,
                v.peak_applied.maxCoeff());
    all = all && v.validated;
  }
  return all ? 0 : 1;
}
