// The study behind the README's "What the simulator shows" table: multi- vs single-model CTC on
// the bundled crossing and on random crossings, under model errors, sampled plants, friction
// models and delay. Prints Markdown. Usage: sim_study [--problems N] [--trials N]
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fivebar/planner/generate.hpp>
#include <fivebar/sim/trials.hpp>

#include "bench/bench_support.hpp"

using namespace fivebar;

namespace {

const char* law_name(ControllerKind k) { return k == ControllerKind::multi_model ? "multi-model" : "single-model"; }

std::string rate(long k, long n) {
  const Interval i = wilson_interval(k, n);
  char b[96];
  std::snprintf(b, sizeof b, "%ld/%ld (%.1f %%, [%.1f, %.1f])", k, n, 100.0 * k / n, 100 * i.lo, 100 * i.hi);
  return b;
}

std::string failures(const std::array<long, 7>& f) {
  std::string s;
  for (size_t i = 1; i < f.size(); ++i)
    if (f[i]) s += std::string(s.empty() ? "" : ", ") + to_string(static_cast<SimFailure>(i)) + " " + std::to_string(f[i]);
  return s.empty() ? "–" : s;
}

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

}  // namespace

int main(int argc, char** argv) {
  long n_problems = 50, n_trials = 1000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--problems")) n_problems = std::atol(argv[i + 1]);
    if (!std::strcmp(argv[i], "--trials")) n_trials = std::atol(argv[i + 1]);
  }
  const Robot r = bench::bundled();
  const Plan ex = plan(r, PlanRequest{}).value;
  const ReferenceTrajectory ref = ReferenceTrajectory::from_trajectory(ex.trajectory);
  const PlantSpec sampled = parse_plant_spec("sampled").value;
  const char* scaled[] = {"scaled:m3=1.1,zz=1.05,fs=1.05,fv=1.05", "scaled:m3=1.1,zz=1.05,fs=0.95,fv=0.95"};
  const ControllerKind laws[] = {ControllerKind::multi_model, ControllerKind::single_model};

  std::printf("### Bundled example (0.1, 0.3) -> (0.0553, 0.2) at 0.5 s -> (0, 0.1) at 1 s\n\n");
  std::printf("| law | plant | verdict | crossings | final error (mm) | peak cmd (N·m) | peak cmd, no limit (N·m) | saturated steps | rms joint error (mrad) |\n|---|---|---|---|---|---|---|---|---|\n");
  for (ControllerKind law : laws) {
    for (const char* spec : {"nominal", scaled[0], scaled[1]}) {
      SimOptions o = sim_options(r);
      o.law.kind = law;
      const Robot plant = make_plant(r, parse_plant_spec(spec).value, 0, 0);
      const SimReport a = bench::replay(r, plant, ref, o);
      o.law.torque_limit = INFINITY;
      const SimReport b = bench::replay(r, plant, ref, o);
      std::printf("| %s | %s | %s | %d | %.3f | %.3g / %.3g | %.3g / %.3g | %d | %.2f |\n", law_name(law), spec,
                  a.validated ? "validated" : to_string(a.failure), a.plant_crossings, a.final_error * 1e3,
                  a.peak_commanded.x(), a.peak_commanded.y(), b.peak_commanded.x(), b.peak_commanded.y(),
                  a.saturated_steps, a.rms_joint_error * 1e3);
    }
  }
  std::printf("\n| law | %ld sampled plants (seed 1) | validated (Wilson 95 %%) | failures |\n|---|---|---|---|\n", n_trials);
  for (ControllerKind law : laws) {
    for (bool delay : {false, true}) {
      SimOptions o = sim_options(r);
      o.law.kind = law;
      o.delay = delay;
      const TrialsSummary t = bench::trials_of(r, sampled, ref, o, n_trials, 1, 2);
      std::printf("| %s | %s | %s | %s |\n", law_name(law), delay ? "one-period delay" : "no delay",
                  rate(t.successes, t.trials).c_str(), failures(t.failures).c_str());
    }
  }

  std::printf("\n### Plant friction model (bundled example, multi-model law)\n\n");
  std::printf("| plant Coulomb smoothing (rad/s) | RK4 step (ms) | final error, nominal (mm) | final error, %s (mm) | %ld sampled plants |\n|---|---|---|---|---|\n", scaled[0], n_trials / 5);
  for (double eps : {0.05, 0.02, 0.01, 0.005}) {
    SimOptions o = sim_options(r);
    o.plant_friction_smoothing = eps;
    const SimReport a = bench::replay(r, r, ref, o);
    const SimReport b = bench::replay(r, make_plant(r, parse_plant_spec(scaled[0]).value, 0, 0), ref, o);
    const TrialsSummary t = bench::trials_of(r, sampled, ref, o, n_trials / 5, 1, 2);
    std::printf("| %g | %.3g | %.3f%s | %.3f%s | %s |\n", eps, 1e3 / (o.sensing_rate * auto_substeps(FrictionModel::tanh, eps, o.sensing_rate)), a.final_error * 1e3,
                a.validated ? "" : std::string(" (" + std::string(to_string(a.failure)) + ")").c_str(), b.final_error * 1e3,
                b.validated ? "" : std::string(" (" + std::string(to_string(b.failure)) + ")").c_str(),
                rate(t.successes, t.trials).c_str());
  }

  std::printf("\n### A path that violates the criterion: degree 5 through the same poses\n\n");
  std::printf("| t_s (s) | t_sᵀẍ(t_s) (m/s²) | law | nominal | %ld sampled plants | peak cmd, no limit (N·m) |\n|---|---|---|---|---|---|\n", n_trials / 5);
  for (double ts : {0.4, 0.5}) {
    PlanRequest rq;
    rq.t_cross = ts;
    const Plan p = plan(r, rq).value;
    const CrossingPolynomial q5 = degree5(p);
    const ReferenceTrajectory ref5 = ReferenceTrajectory::from_trajectory(Trajectory{q5, r.working_mode, {}});
    for (ControllerKind law : laws) {
      SimOptions o = sim_options(r);
      o.law.kind = law;
      const SimReport a = bench::replay(r, r, ref5, o);
      const TrialsSummary t = bench::trials_of(r, sampled, ref5, o, n_trials / 5, 1, 2);
      o.law.torque_limit = INFINITY;
      const SimReport b = bench::replay(r, r, ref5, o);
      std::printf("| %.1f | %.3f | %s | %s | %s | %.3g |\n", ts, p.trajectory.crossing.null_direction.dot(q5.derivative(ts, 2)), law_name(law),
                  a.validated ? "validated" : to_string(a.failure), rate(t.successes, t.trials).c_str(),
                  b.peak_commanded.maxCoeff());
    }
  }

  std::printf("\n### %ld random crossings (fivebar-plan --generate, seed 7)\n\n", n_problems);
  const std::vector<PlanRequest> problems = generate_problems(r, n_problems, 7);
  std::printf("| law | nominal | %s | %s | sampled (%ld plants each) | failures (all columns) |\n|---|---|---|---|---|---|\n", scaled[0], scaled[1], n_trials / 10);
  for (ControllerKind law : laws) {
    long nom = 0, s0 = 0, s1 = 0, mc = 0, mcn = 0;
    std::array<long, 7> fails{};
    for (const PlanRequest& rq : problems) {
      const Plan p = plan(r, rq).value;
      const ReferenceTrajectory rf = ReferenceTrajectory::from_trajectory(p.trajectory);
      SimOptions o = sim_options(r);
      o.law.kind = law;
      for (int which = 0; which < 3; ++which) {
        const Robot plant = which == 0 ? r : make_plant(r, parse_plant_spec(scaled[which - 1]).value, 0, 0);
        const SimReport rep = bench::replay(r, plant, rf, o);
        (which == 0 ? nom : which == 1 ? s0 : s1) += rep.validated;
        ++fails[static_cast<size_t>(rep.failure)];
      }
      const TrialsSummary t = bench::trials_of(r, sampled, rf, o, n_trials / 10, 1, 2);
      for (size_t f = 1; f < fails.size(); ++f) fails[f] += t.failures[f];
      mc += t.successes;
      mcn += t.trials;
    }
    const long n = static_cast<long>(problems.size());
    std::printf("| %s | %s | %s | %s | %s | %s |\n", law_name(law), rate(nom, n).c_str(), rate(s0, n).c_str(),
                rate(s1, n).c_str(), rate(mc, mcn).c_str(), failures(fails).c_str());
  }
  return 0;
}
