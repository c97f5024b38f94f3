// The study behind the README's "What the simulator shows": multi- vs single-model CTC on the
// bundled crossing and on random crossings, under model errors and sampled plants, each part of
// the verdict apart, on the idealised plant, on exact Coulomb friction with stiction, on the
// realistic profile and on MuJoCo (with ideal and with realistic sensing). Prints Markdown.
// Usage: sim_study [--problems N] [--trials N] [--mujoco-trials N] [--jobs J]
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <fivebar/planner/generate.hpp>
#include <fivebar/sim/trials.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

namespace {

const char* law_name(ControllerKind k) { return k == ControllerKind::multi_model ? "multi-model" : "single-model"; }

// The plants and sensing the study compares (README "Plant profiles", "An independent engine").
// breakaway_fs: the plant's breakaway torque is its Coulomb level fs (the robot file's assumed
// friction section left out), the physics of MuJoCo's frictionloss.
struct Setting {
  const char* name;
  bool mujoco = false, realistic = false, coulomb = false, recommended = false, breakaway_fs = false;
};
const Setting kIdeal{"ideal (tanh plant, ideal sensing)"};
const Setting kCoulomb{"exact Coulomb + stiction, ideal sensing", false, false, true};
const Setting kCoulombFs{"exact Coulomb, breakaway = fs, ideal sensing", false, false, true, false, true};
const Setting kRealistic{"realistic profile", false, true};
const Setting kRealisticFs{"realistic, breakaway = fs", false, true, false, false, true};
const Setting kRecommended{"realistic, desired+error, Ki 10000", false, true, false, true};
const Setting kMujoco{"MuJoCo, ideal sensing", true};
const Setting kMujocoRealistic{"MuJoCo, realistic sensing", true, true};

Robot plant_robot(const Robot& r, const Setting& s) {
  Robot out = r;
  if (s.breakaway_fs) out.friction = FrictionParams{}, out.friction_uncertainty = FrictionParams{};
  return out;
}

SimOptions apply(SimOptions o, const Setting& s) {
  if (s.realistic) o = with_profile(o, PlantProfile::realistic);
  if (s.coulomb) o.plant_friction = FrictionModel::coulomb;
  if (s.mujoco) o.engine = SimEngine::mujoco, o.plant_friction = FrictionModel::coulomb;  // its frictionloss
  if (s.recommended) o.law.friction_compensation = FrictionCompensation::desired_error, o.law.ki = 1e4;
  return o;
}

std::string rate(long k, long n) {
  const Interval i = wilson_interval(k, n);
  char b[96];
  std::snprintf(b, sizeof b, "%ld/%ld (%.1f %%, [%.1f, %.1f])", k, n, 100.0 * k / n, 100 * i.lo, 100 * i.hi);
  return b;
}
std::string count(long k, long n) { return std::to_string(k) + "/" + std::to_string(n); }

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Failures by kind, with what tells why: the median final error of the inaccurate runs, and how
// far short of the singular set (SimReport::min_alignment) the runs that did not cross stayed, and
// how many inaccurate runs ended stopped on the set (bench::stuck_on_set: the distal links aligned
// at the end, docs/simulation.md "What the simulator shows").
std::string failures(const std::vector<SimReport>& reps) {
  std::array<long, 8> n{};
  std::vector<double> err, short_by;
  long stopped = 0, reached = 0;
  for (const SimReport& r : reps) {
    ++n[static_cast<size_t>(r.failure)];
    if (r.failure == SimFailure::final_error) err.push_back(r.final_error), stopped += bench::stuck_on_set(r);
    if (r.failure == SimFailure::not_crossed) short_by.push_back(std::max(0.0, r.min_alignment)), reached += r.min_alignment < 1e-9;
  }
  std::string s;
  char b[96];
  for (size_t i = 1; i < n.size(); ++i) {
    if (!n[i]) continue;
    s += std::string(s.empty() ? "" : ", ") + to_string(static_cast<SimFailure>(i)) + " " + std::to_string(n[i]);
    if (static_cast<SimFailure>(i) == SimFailure::final_error)
      std::snprintf(b, sizeof b, " (median %.2f mm; %ld stopped on the set)", median(err) * 1e3, stopped), s += b;
    if (static_cast<SimFailure>(i) == SimFailure::not_crossed)
      std::snprintf(b, sizeof b, " (median %.2g mm short; %ld reached the set)", median(short_by) * 1e3, reached), s += b;
  }
  return s.empty() ? "–" : s;
}

std::string cell(const SimReport& r) {
  char b[96];
  std::snprintf(b, sizeof b, "%s %.3g mm", r.validated ? "validated" : to_string(r.failure), r.final_error * 1e3);
  return b;
}

// Each part and validated over a set of replays.
struct Tally {
  long n = 0, validated = 0;
  std::array<long, kVerdictParts> part{};
  std::vector<SimReport> reports;
  void add(const SimReport& r) {
    ++n, validated += r.validated;
    for (int p = 0; p < kVerdictParts; ++p) part[p] += r.part[p];
    reports.push_back(r);
  }
  void add(const TrialsSummary& t) {
    for (const SimReport& r : t.reports) add(r);
  }
};

// Degree 5 through the example's poses (x, ẋ at the ends, x(ts), min ∫‖ẍ‖²): no w_p condition.
CrossingPolynomial degree5(const Plan& ex) {
  CrossingPolynomial q;
  q.ts = ex.trajectory.poly.ts, q.tscale = ex.trajectory.poly.tscale, q.tf = ex.trajectory.poly.tf;
  const double w0 = -q.ts / q.tscale, w1 = (q.tf - q.ts) / q.tscale;
  Eigen::Matrix<double, 11, 11> kkt = Eigen::Matrix<double, 11, 11>::Zero();
  for (int k = 0; k < 6; ++k) {
    kkt(6, k) = std::pow(w0, k), kkt(7, k) = k * std::pow(w0, std::max(0, k - 1)), kkt(8, k) = k == 0;
    kkt(9, k) = std::pow(w1, k), kkt(10, k) = k * std::pow(w1, std::max(0, k - 1));
    for (int j = 0; j < 6; ++j) {
      const int e = j + k - 3;
      kkt(j, k) = j < 2 || k < 2 ? 0.0 : 2.0 * j * (j - 1) * k * (k - 1) * (std::pow(w1, e) - std::pow(w0, e)) / e;
    }
  }
  kkt.topRightCorner<6, 5>() = kkt.bottomLeftCorner<5, 6>().transpose();
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix<double, 11, 1> rhs = Eigen::Matrix<double, 11, 1>::Zero();
    rhs.tail<5>() << ex.request.start[axis], 0, ex.request.singular[axis], ex.request.end[axis], 0;
    (axis == 0 ? q.cx : q.cy) = kkt.fullPivLu().solve(rhs).head<6>();
  }
  return q;
}

// f(i) for i in [0, n) on `jobs` threads, results in index order (independent of jobs).
template <class T, class F>
std::vector<T> parallel_map(long n, int jobs, F f) {
  std::vector<T> out(static_cast<size_t>(n));
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j)
    pool.emplace_back([&, j] {
      for (long i = j; i < n; i += jobs) out[static_cast<size_t>(i)] = f(i);
    });
  for (std::thread& t : pool) t.join();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  long n_problems = 50, n_trials = 1000, n_mujoco = 200;
  int jobs = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--problems")) n_problems = std::atol(argv[i + 1]);
    if (!std::strcmp(argv[i], "--trials")) n_trials = std::atol(argv[i + 1]);
    if (!std::strcmp(argv[i], "--mujoco-trials")) n_mujoco = std::atol(argv[i + 1]);
    if (!std::strcmp(argv[i], "--jobs")) jobs = std::atoi(argv[i + 1]);
  }
#ifndef FIVEBAR_HAVE_MUJOCO
  std::fprintf(stderr, "sim_study: built without MuJoCo; its rows are left out\n");
  const bool have_mujoco = false;
#else
  const bool have_mujoco = true;
#endif
  std::vector<const Setting*> settings{&kIdeal, &kCoulomb, &kCoulombFs, &kRealistic, &kRealisticFs};
  if (have_mujoco) settings.push_back(&kMujoco), settings.push_back(&kMujocoRealistic);
  const auto trials_for = [&](const Setting* s, long native) { return s->mujoco ? std::max(1L, native * n_mujoco / n_trials) : native; };

  const Robot r = bench::bundled();
  const Plan ex = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(ex.trajectory);
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  const char* scaled[] = {"scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05", "scaled:m3=1.1,zz=1.05,fs=0.95,fv=0.95"};
  const ControllerKind laws[] = {ControllerKind::multi_model, ControllerKind::single_model};

  std::printf("### Bundled example (%g, %g) -> (%.4g, %.4g) at %g s -> (%g, %g) at %g s, degree %d\n\n",
              ex.request.start.x(), ex.request.start.y(), ex.request.singular.x(), ex.request.singular.y(),
              ex.trajectory.poly.ts, ex.request.end.x(), ex.request.end.y(), ex.trajectory.poly.tf, ex.request.degree);
  std::printf("Verdict and final error:\n\n| law | plant |");
  for (const Setting* s : settings) std::printf(" %s |", s->name);
  std::printf("\n|---|---|");
  for (size_t i = 0; i < settings.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (ControllerKind law : laws)
    for (const char* spec : {"nominal", scaled[0], scaled[1]}) {
      std::printf("| %s | %s |", law_name(law), spec);
      for (const Setting* s : settings) {
        const Robot rs = plant_robot(r, *s);
        SimOptions o = apply(sim_options(r, law), *s);
        std::printf(" %s |", cell(bench::replay(rs, make_plant(rs, parse_plant_spec(spec).value, 0, 0), ref, o)).c_str());
      }
      std::printf("\n");
    }

  std::printf("\nTorques (ideal plant; \"no limit\" reruns with the torque limit off):\n\n");
  std::printf("| law | plant | peak cmd (N·m) | peak cmd, no limit (N·m) | saturated steps | rms joint error (mrad) |\n|---|---|---|---|---|---|\n");
  for (ControllerKind law : laws)
    for (const char* spec : {"nominal", scaled[0], scaled[1]}) {
      SimOptions o = sim_options(r, law);
      const Robot plant = make_plant(r, parse_plant_spec(spec).value, 0, 0);
      const SimReport a = bench::replay(r, plant, ref, o);
      o.law.torque_limit = INFINITY;
      const SimReport b = bench::replay(r, plant, ref, o);
      std::printf("| %s | %s | %.3g / %.3g | %.3g / %.3g | %d | %.2f |\n", law_name(law), spec, a.peak_commanded.x(),
                  a.peak_commanded.y(), b.peak_commanded.x(), b.peak_commanded.y(), a.saturated_steps, a.rms_joint_error * 1e3);
    }

  std::printf("\nSampled plants (seed 1; %ld trials, %ld on MuJoCo), each part with its Wilson 95 %% interval:\n\n", n_trials, n_mujoco);
  std::printf("| law | plant, sensing | crossed | accurate | safe | effort | validated | failures |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<const Setting*> mc_settings = settings;
  mc_settings.insert(mc_settings.begin() + 5, &kRecommended);
  for (ControllerKind law : laws)
    for (const Setting* s : mc_settings) {
      const SimOptions o = apply(sim_options(r, law), *s);
      const TrialsSummary t = bench::trials_of(plant_robot(r, *s), sampled, ref, o, trials_for(s, n_trials), 1, jobs);
      std::printf("| %s | %s |", law_name(law), s->name);
      for (int p = 0; p < kVerdictParts; ++p) std::printf(" %s |", rate(t.passed[p], t.trials).c_str());
      std::printf(" %s | %s |\n", rate(t.successes, t.trials).c_str(), failures(t.reports).c_str());
    }

  std::printf("\n### A path that violates the criterion: degree 5 through the same poses\n\n");
  std::printf("| t_s (s) | t_sᵀẍ(t_s) (m/s²) | law | plant, sensing | nominal | %ld sampled plants, validated | peak cmd, no limit (N·m) |\n|---|---|---|---|---|---|---|\n", n_trials / 5);
  for (double ts : {0.4, 0.5}) {
    PlanRequest rq;
    rq.t_cross = ts * ex.trajectory.poly.tf;
    const Plan p = plan(r, rq).value;
    const CrossingPolynomial q5 = degree5(p);
    const ReferenceTrajectory ref5 = ReferenceTrajectory::from_trajectory(Trajectory{q5, r.working_mode, {}});
    for (ControllerKind law : laws)
      for (const Setting* s : {&kIdeal, &kRealistic}) {
        SimOptions o = apply(sim_options(r, law), *s);
        const SimReport a = bench::replay(r, r, ref5, o);
        const TrialsSummary t = bench::trials_of(r, sampled, ref5, o, n_trials / 5, 1, jobs);
        o.law.torque_limit = INFINITY;
        const SimReport b = bench::replay(r, r, ref5, o);
        std::printf("| %.2g | %.3f | %s | %s | %s | %s | %.3g |\n", rq.t_cross,
                    p.trajectory.crossing.null_direction.dot(q5.derivative(rq.t_cross, 2)), law_name(law), s->name,
                    cell(a).c_str(), rate(t.successes, t.trials).c_str(), b.peak_commanded.maxCoeff());
      }
  }

  const long per_problem = std::max(1L, n_trials / 10);
  std::printf("\n### %ld random crossings (fivebar-plan --generate, seed 7)\n\n", n_problems);
  std::printf("Each crossing on the nominal plant, on the two systematic errors and on %ld sampled plants (%ld on MuJoCo):\n\n",
              per_problem, trials_for(&kMujoco, per_problem));
  const long first = trials_for(&kMujoco, per_problem);
  std::printf("| law | plant, sensing | nominal | %s | %s | sampled: crossed | accurate | safe | validated | validated, first %ld plants | failures (all columns) |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
              scaled[0], scaled[1], first);
  const std::vector<PlanRequest> problems = generate_problems(r, n_problems, 7);
  std::vector<Plan> plans;
  for (const PlanRequest& rq : problems) plans.push_back(plan(r, rq).value);
  for (ControllerKind law : laws)
    for (const Setting* s : mc_settings) {
      struct Row {
        SimReport fixed[3];
        TrialsSummary mc;
      };
      const SimOptions o = apply(sim_options(r, law), *s);
      const Robot rs = plant_robot(r, *s);
      const std::vector<Row> rows = parallel_map<Row>(n_problems, jobs, [&](long i) {
        const ReferenceTrajectory rf = ReferenceTrajectory::from_trajectory(plans[static_cast<size_t>(i)].trajectory);
        Row row;
        for (int which = 0; which < 3; ++which) {
          const Robot plant = which == 0 ? rs : make_plant(rs, parse_plant_spec(scaled[which - 1]).value, 0, 0);
          row.fixed[which] = bench::replay(rs, plant, rf, o);
        }
        row.mc = bench::trials_of(rs, sampled, rf, o, trials_for(s, per_problem), 1, 1);
        return row;
      });
      Tally fixed[3], mc, all, head;  // head: the first `first` plants of each crossing (MuJoCo's sample)
      for (const Row& row : rows) {
        for (int w = 0; w < 3; ++w) fixed[w].add(row.fixed[w]), all.add(row.fixed[w]);
        mc.add(row.mc), all.add(row.mc);
        for (long k = 0; k < std::min<long>(first, static_cast<long>(row.mc.reports.size())); ++k) head.add(row.mc.reports[static_cast<size_t>(k)]);
      }
      std::printf("| %s | %s | %s | %s | %s |", law_name(law), s->name, count(fixed[0].validated, fixed[0].n).c_str(),
                  count(fixed[1].validated, fixed[1].n).c_str(), count(fixed[2].validated, fixed[2].n).c_str());
      for (VerdictPart p : {VerdictPart::crossed, VerdictPart::accurate, VerdictPart::safe})
        std::printf(" %s |", rate(mc.part[static_cast<int>(p)], mc.n).c_str());
      std::printf(" %s | %s | %s |\n", rate(mc.validated, mc.n).c_str(), rate(head.validated, head.n).c_str(), failures(all.reports).c_str());
      std::fflush(stdout);
    }
  return 0;
}
