// The study behind README "Robust crossings" (not a benchmark; run by hand or by
// scripts/robust-study.sh): the bundled example and generated crossings, each designed three ways
// (the planner's closed form, the torque optimum, the robust design), under each error model. The
// closed form and the torque optimum are replayed on the robust search's certification plants;
// what the tool writes is replayed there too (robust_on_certification: biased, those plants chose
// it) and on a third, independent sample of as many plants (robust). One CSV row per (crossing,
// condition, design).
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
#include <fivebar/model/random.hpp>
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

// The rates of a Monte Carlo (as design_robust reports them, without the in-sample score).
pipeline::DesignRates rates(const TrialsSummary& t) {
  pipeline::DesignRates d;
  d.trials = t.trials, d.validated = t.successes, d.validated_ci = t.ci, d.passed = t.passed, d.ci = t.part_ci;
  for (const SimReport& rep : t.reports) {
    d.peak_torque = std::max(d.peak_torque, rep.peak_applied.maxCoeff());
    d.crossed_safe += rep.passed(VerdictPart::crossed) && rep.passed(VerdictPart::safe);
  }
  return d;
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
        row(id.c_str(), c, "torque", rates(tr.value), peak_feedforward(robot, t.value.plan), t.value.plan,
            robot.control.cond_threshold, nullptr);
      } else {
        std::fprintf(stderr, "%s %s: torque optimum failed: %s\n", id.c_str(), c.name.c_str(), t.error.message.c_str());
      }
      Robot rc = robot;
      rc.control.cond_threshold = d.value.cond_threshold;
      // What the tool writes, on the certification plants that decided to write it (biased: never
      // below the closed form there), and on a third, independent sample (the study's figure).
      row(id.c_str(), c, "robust_on_certification", s.improved ? s.certified_candidate : s.certified_closed_form,
          peak_feedforward(rc, d.value.plan), d.value.plan, d.value.cond_threshold, &s);
      const std::uint64_t validation_seed = Rng::stream(s.certify_seed, 0x76616c6964ull).next();
      const SimOptions sv = with_profile(sim_options(rc), c.profile);
      const Result<TrialsSummary, SimError> tv = run_trials(rc, o.plants, ReferenceTrajectory::from_trajectory(d.value.plan.trajectory),
                                                            sv, certify, validation_seed, jobs);
      row(id.c_str(), c, "robust", rates(tv.value), peak_feedforward(rc, d.value.plan), d.value.plan, d.value.cond_threshold, &s);
      std::fprintf(stderr, "%s %s: %s (%d candidates, %.1f s)\n", id.c_str(), c.name.c_str(), s.message.c_str(), s.evaluations,
                   s.seconds);
    }
  }
  return 0;
}
