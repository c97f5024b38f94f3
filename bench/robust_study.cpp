// The study behind README "Robust crossings" (not a benchmark; run by hand or by
// scripts/robust-study.sh): the bundled example and generated crossings, each designed three ways
// (the planner's closed form, the torque optimum, the robust design) and all three certified on
// the same fresh plants, under each error model. One CSV row per (crossing, condition, design).
//
//   robust_study [--crossings N] [--seed S] [--trials N] [--evaluations M] [--budget S]
//                [--certify N] [--jobs J] [--conditions sampled,box,realistic] > study.csv
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include <fivebar/pipeline/robust.hpp>
#include <fivebar/planner/generate.hpp>
#include <fivebar/problems/optimize.hpp>
#include <fivebar/sim/reference.hpp>
#include <fivebar/trajectory/trajectory.hpp>

using namespace fivebar;

namespace {

struct Condition {
  std::string name, plants;
  PlantProfile profile;
};

double peak_feedforward(const Robot& r, const Plan& p) {
  std::vector<Sample> s;
  sample(r, p.trajectory, 1000.0, s);
  double m = 0;
  for (const Sample& x : s) m = std::max(m, x.tau.cwiseAbs().maxCoeff());
  return m;
}

void row(const char* crossing, const Condition& c, const char* design, const pipeline::DesignRates& d, double peak_ff,
         const Plan& p, double threshold, const pipeline::RobustSummary* s) {
  auto lo = [&](int k) { return 100 * d.ci[static_cast<size_t>(k)].lo; };
  auto hi = [&](int k) { return 100 * d.ci[static_cast<size_t>(k)].hi; };
  std::printf("%s,%s,%s,%ld,%ld,%ld,%ld,%ld,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.3f,%.3f,%.4f,%.4f,%.4g,%d,%d,%.1f,%d,%ld,%ld,%.3g\n",
              crossing, c.name.c_str(), design, d.trials, d.passed[0], d.crossed_safe, d.passed[1], d.validated, lo(0), hi(0),
              lo(1), hi(1), 100 * d.validated_ci.lo, 100 * d.validated_ci.hi, peak_ff, d.peak_torque, p.request.t_cross,
              p.request.duration, threshold, s ? s->improved : 0, s ? s->evaluations : 0, s ? s->seconds : 0.0,
              s ? s->certified : 0, s ? s->gained : 0L, s ? s->lost : 0L, s ? s->p_value : 1.0);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  long crossings = 50, trials = 100, certify = 1000;
  int evaluations = 60, jobs = 2;
  double budget = 30;
  std::uint64_t seed = 14;
  std::string conditions = "sampled,box,realistic";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--crossings") crossings = std::atol(v.c_str());
    else if (k == "--seed") seed = std::strtoull(v.c_str(), nullptr, 10);
    else if (k == "--trials") trials = std::atol(v.c_str());
    else if (k == "--evaluations") evaluations = std::atoi(v.c_str());
    else if (k == "--budget") budget = std::atof(v.c_str());
    else if (k == "--certify") certify = std::atol(v.c_str());
    else if (k == "--jobs") jobs = std::atoi(v.c_str());
    else if (k == "--conditions") conditions = v;
    else {
      std::fprintf(stderr, "robust_study: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const Robot robot = bench::bundled();
  std::vector<Condition> conds;
  std::stringstream ss(conditions);
  for (std::string c; std::getline(ss, c, ',');) {
    if (c == "sampled") conds.push_back({c, "sampled", PlantProfile::ideal});
    else if (c == "box") conds.push_back({c, "box:m3=0.10,zz=0.05,fs=0.05,fv=0.05", PlantProfile::ideal});
    else if (c == "realistic") conds.push_back({c, "sampled", PlantProfile::realistic});
    else return std::fprintf(stderr, "robust_study: unknown condition %s\n", c.c_str()), 2;
  }
  std::vector<PlanRequest> problems{PlanRequest{}};  // the bundled example first
  for (const PlanRequest& g : generate_problems(robot, crossings, seed)) problems.push_back(g);
  std::printf("crossing,condition,design,trials,crossed,crossed_safe,accurate,validated,crossed_lo,crossed_hi,accurate_lo,"
              "accurate_hi,validated_lo,validated_hi,peak_tau_plan,peak_tau_applied,t_cross,duration,cond_threshold,improved,"
              "evaluations,search_seconds,candidate_certified,gained,lost,p_value\n");
  for (size_t i = 0; i < problems.size(); ++i) {
    const std::string id = i == 0 ? "example" : "g" + std::to_string(i - 1);
    for (const Condition& c : conds) {
      pipeline::RobustOptions o;
      o.plants = parse_plant_spec(c.plants).value;
      o.profile = c.profile;
      o.trials = trials, o.max_evaluations = evaluations, o.budget = budget, o.certify_trials = certify, o.jobs = jobs;
      o.seed = 1000 + i;
      const Result<pipeline::RobustResult, pipeline::Failure> d = design_robust(robot, problems[i], {}, o);
      if (!d.ok()) {
        std::fprintf(stderr, "%s %s: %s\n", id.c_str(), c.name.c_str(), d.error.message.c_str());
        continue;
      }
      const pipeline::RobustSummary& s = d.value.summary;
      const Result<Plan, PlanFailure> cf = plan(robot, problems[i]);
      row(id.c_str(), c, "closed_form", s.certified_closed_form, peak_feedforward(robot, cf.value), cf.value,
          robot.control.cond_threshold, nullptr);
      // The torque optimum, certified on the same fresh plants.
      problems::OptimizeOptions oo;
      const Result<problems::Optimized, problems::OptimizeFailure> t = problems::optimize(robot, problems[i], oo);
      if (t.ok()) {
        const SimOptions so = with_profile(sim_options(robot), c.profile);
        const Result<TrialsSummary, SimError> tr = run_trials(robot, o.plants, ReferenceTrajectory::from_trajectory(t.value.plan.trajectory),
                                                              so, certify, s.certify_seed, jobs);
        pipeline::DesignRates dr;
        dr.trials = tr.value.trials, dr.validated = tr.value.successes, dr.validated_ci = tr.value.ci;
        dr.passed = tr.value.passed, dr.ci = tr.value.part_ci;
        for (const SimReport& rep : tr.value.reports) {
          dr.peak_torque = std::max(dr.peak_torque, rep.peak_applied.maxCoeff());
          dr.crossed_safe += rep.passed(VerdictPart::crossed) && rep.passed(VerdictPart::safe);
        }
        row(id.c_str(), c, "torque", dr, peak_feedforward(robot, t.value.plan), t.value.plan, robot.control.cond_threshold, nullptr);
      } else {
        std::fprintf(stderr, "%s %s: torque optimum failed: %s\n", id.c_str(), c.name.c_str(), t.error.message.c_str());
      }
      Robot rc = robot;
      rc.control.cond_threshold = d.value.cond_threshold;
      row(id.c_str(), c, "robust", s.improved ? s.certified_candidate : s.certified_closed_form, peak_feedforward(rc, d.value.plan),
          d.value.plan, d.value.cond_threshold, &s);
      std::fprintf(stderr, "%s %s: %s (%d candidates, %.1f s)\n", id.c_str(), c.name.c_str(), s.message.c_str(), s.evaluations,
                   s.seconds);
    }
  }
  return 0;
}
