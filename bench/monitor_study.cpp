// The crossing monitor's study (README "Crossing monitor"): over the bundled example and N
// generated crossings, single- and multi-model laws, ideal and realistic sensing, the plant with
// the errors (m3 +10 %, zz, fs, fv +5 %) and sampled plants, the monitor's decisions
// against the plant's truth, and what the tracked branch does to the verdict. Not a benchmark;
// run by hand: monitor_study [N=50] [PLANTS=20] [MODEL_ERROR m, default: from the robot file]
// [VERIFY 0|1, default 1: the dynamic check of each decision] [LEVEL, default
// MonitorOptions::verify_ratio] [SEED, default 2026] [CONFIRM 0|1, default 0:
// MonitorOptions::require_confirmation].
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fivebar/io/robot_file.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/planner/plan.hpp>
#include <fivebar/sim/trials.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

namespace {

struct Tally {
  long runs = 0, passages = 0, correct = 0, wrong = 0, ambiguous = 0, failed = 0, missed = 0, false_alarms = 0;
  long crossed = 0, accurate = 0;
  long first_wrong = 0, revised = 0, revised_right = 0;  // the decisions before the dynamic check, its revisions
  double max_latency = 0, max_first_latency = 0;
  void add(const SimReport& r) {
    ++runs;
    crossed += r.crossed, accurate += r.within_tolerance;
    for (const SimReport::MonitorRecord& m : r.passages) {
      ++passages;
      if (m.passage.outcome == PassageOutcome::ambiguous) ++ambiguous;
      else if (m.correct()) ++correct;
      else ++wrong;
      const bool plant_crossed = m.plant_before != m.plant_after;
      first_wrong += m.passage.first_outcome != PassageOutcome::ambiguous &&
                     (m.passage.first_outcome == PassageOutcome::crossed) != plant_crossed;
      revised += m.passage.revised, revised_right += m.passage.revised && m.correct();
      max_latency = std::max(max_latency, m.passage.t_decided - m.plant_closest);
      max_first_latency = std::max(max_first_latency, m.passage.t_first_decision - m.plant_closest);
    }
    const bool f = !r.crossed && r.stop_time < 0;
    failed += f, missed += f && !r.alarm, false_alarms += r.crossed && r.alarm;
  }
};

std::string pct(long k, long n) {
  const Interval ci = wilson_interval(k, n);
  char b[80];
  std::snprintf(b, sizeof b, "%ld/%ld [%.1f, %.1f] %%", k, n, 100 * ci.lo, 100 * ci.hi);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 50, plants = argc > 2 ? std::atol(argv[2]) : 20;
  const double model_error = argc > 3 ? std::atof(argv[3]) : -1;
  const bool verify = argc > 4 ? std::atoi(argv[4]) != 0 : true;
  const double level = argc > 5 ? std::atof(argv[5]) : 0;
  const unsigned long seed = argc > 6 ? std::strtoul(argv[6], nullptr, 10) : 2026;
  const bool confirm = argc > 7 && std::atoi(argv[7]) != 0;
  const Robot robot = bench::bundled();  // exits with the reason when the robot file is not found
  std::vector<PlanRequest> problems = generate_problems(robot, n, seed);
  problems.insert(problems.begin(), PlanRequest{});
  std::vector<Trajectory> plans;
  for (const PlanRequest& rq : problems)
    if (const Result<Plan, PlanFailure> p = plan(robot, rq); p.ok()) plans.push_back(p.value.trajectory);
  std::printf("%zu crossings (the bundled example and %ld generated, seed %lu), %ld sampled plants each + the scaled plant; "
              "monitor model_error %.3g m, revision level %g%s\n",
              plans.size(), n, seed, plants, model_error >= 0 ? model_error : sim_options(robot).monitor.model_error,
              level > 0 ? level : sim_options(robot).monitor.verify_ratio, confirm ? ", require_confirmation" : "");
  std::printf("| law | sensing | plants | passages wrong | ambiguous | failed crossings missed | false alarms | max latency |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  const PlantSpec scaled = parse_plant_spec("scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05").value;
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  for (ControllerKind law : {ControllerKind::multi_model, ControllerKind::single_model})
    for (PlantProfile prof : {PlantProfile::ideal, PlantProfile::realistic})
      for (int which = 0; which < 2; ++which) {
        Tally t, tracked;
        for (size_t i = 0; i < plans.size(); ++i) {
          const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(plans[i]);
          SimOptions o = with_profile(sim_options(robot, law), prof);
          if (model_error >= 0) o.monitor.model_error = model_error;
          o.monitor.verify = verify;
          if (level > 0) o.monitor.verify_ratio = level;
          o.monitor.require_confirmation = confirm;
          for (long k = 0; k < (which == 0 ? 1 : plants); ++k) {
            const Robot plant = make_plant(robot, which == 0 ? scaled : sampled, 7 + i, k);
            const SimOptions ok = trial_options(o, 7 + i, k);
            if (const Result<SimReport, SimError> r = simulate(robot, plant, ref, ok); r.ok()) t.add(r.value);
            SimOptions ot = ok;
            ot.tracked_branch = true;
            if (const Result<SimReport, SimError> r = simulate(robot, plant, ref, ot); r.ok()) tracked.add(r.value);
          }
        }
        std::printf("| %s | %s | %s | %s | %s | %s | %s | %.0f ms |\n", to_string(law), to_string(prof),
                    which == 0 ? "m3 +10 %, zz, fs, fv +5 %" : "sampled", pct(t.wrong, t.passages).c_str(),
                    pct(t.ambiguous, t.passages).c_str(), pct(t.missed, t.failed).c_str(),
                    pct(t.false_alarms, t.crossed).c_str(), 1e3 * t.max_latency);
        std::printf("|   before the dynamic check | wrong %s | revised %ld, %ld of them right | | | | %.0f ms |\n",
                    pct(t.first_wrong, t.passages).c_str(), t.revised, t.revised_right, 1e3 * t.max_first_latency);
        std::printf("|   crossed / accurate | nearest-desired estimate %s / %s | tracked branch %s / %s | | | | |\n",
                    pct(t.crossed, t.runs).c_str(), pct(t.accurate, t.runs).c_str(), pct(tracked.crossed, tracked.runs).c_str(),
                    pct(tracked.accurate, tracked.runs).c_str());
        std::fflush(stdout);
      }
  return 0;
}
