// Robust crossings (pipeline/robust.hpp; README "Robust crossings", docs/robust.md).
#include <fivebar/pipeline/robust.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <tuple>

#include <fivebar/model/random.hpp>
#include <fivebar/planner/check.hpp>
#include <fivebar/planner/format.hpp>
#include <fivebar/problems/design.hpp>
#include <fivebar/sim/reference.hpp>

namespace fivebar::pipeline {
namespace {

using R = Result<RobustResult, Failure>;
constexpr double kMarginScale = 0.005;  // m: a turn-back this far short of the Type 2 set scores e^-1
constexpr double kInfeasible = -0.5;    // the score of a candidate the planner or the checker refuses

Result<void, Failure> bad(const char* field, const std::string& message) {
  return Result<void, Failure>::failure(Failure::bad_input, field, message);
}

// A trial's graded score (RobustSummary): 2 validated; (1, 2) crossed and safe but not accurate;
// (0, 1] safe, not crossed, by how close it came to the Type 2 set; 0 unsafe.
double trial_score(const SimReport& r, double tolerance) {
  if (r.validated) return 2.0;
  if (!r.passed(VerdictPart::safe)) return 0.0;
  if (r.passed(VerdictPart::crossed)) return 1.0 + std::exp(-(r.final_error - tolerance) / tolerance);
  const double m = std::isfinite(r.min_alignment) ? std::max(0.0, r.min_alignment) : 1.0;
  return std::exp(-m / kMarginScale);
}

DesignRates rates_of(const TrialsSummary& t, double tolerance, bool with_score) {
  DesignRates d;
  d.trials = t.trials;
  d.validated = t.successes;
  d.validated_ci = t.ci;
  d.passed = t.passed;
  d.ci = t.part_ci;
  double sum = 0;
  for (const SimReport& r : t.reports) {
    d.crossed_safe += r.passed(VerdictPart::crossed) && r.passed(VerdictPart::safe);
    if (with_score) sum += trial_score(r, tolerance);
    d.peak_torque = std::max(d.peak_torque, r.peak_applied.maxCoeff());
  }
  d.score = with_score && t.trials > 0 ? sum / (2.0 * static_cast<double>(t.trials)) : 0.0;
  return d;
}

// a dominates b: no fewer crossed and safe, no fewer validated, more of one.
bool dominates(const DesignRates& a, const DesignRates& b) {
  return a.crossed_safe >= b.crossed_safe && a.validated >= b.validated &&
         (a.crossed_safe > b.crossed_safe || a.validated > b.validated);
}

// Per trial: crossed ∧ safe, and validated.
struct Outcomes {
  std::vector<char> crossed_safe, validated;
};
Outcomes outcomes_of(const TrialsSummary& t) {
  Outcomes o;
  for (const SimReport& r : t.reports) {
    o.crossed_safe.push_back(r.passed(VerdictPart::crossed) && r.passed(VerdictPart::safe));
    o.validated.push_back(r.validated);
  }
  return o;
}

// The unit box [0, 1]^n of the search and its map to designs.
struct Space {
  double sigma_lo = 0, sigma_hi = 0, logc_lo = 0, logc_hi = 0, tf_lo = 0, tf_hi = 0;
  bool tf = false, locus = false;
  problems::LocusRange range;
  int nz = 0;         // free coefficients
  double zr = 0.0;    // z_i in [-zr, zr]
  int scan_dims() const { return 2 + tf + locus; }
  int dims() const { return scan_dims() + nz; }
};

// The radical-inverse (Halton) sequence in base `b`: a space-filling scan, the same on every run.
double halton(int i, int b) {
  double f = 1, r = 0;
  for (; i > 0; i /= b) f /= b, r += f * (i % b);
  return r;
}

}  // namespace

// P(X >= k) for X ~ Binomial(n, 1/2): the exact one-sided sign test of k gains in n discordant
// pairs. Log terms by the recurrence ln C(n, i+1) = ln C(n, i) + ln((n - i)/(i + 1)) (0.5^n
// underflows beyond n = 1074; no lgamma, whose glibc version writes a global), summed relative to
// the tail's largest term, the one nearest n/2.
double sign_test(long k, long n) {
  if (k <= 0) return 1.0;
  if (k > n) return 0.0;
  const long top = std::max(k, n / 2);
  const double ln2n = static_cast<double>(n) * std::log(2.0);
  double lc = 0.0, peak = 0.0;  // ln C(n, i)
  for (long i = 0; i < top; ++i) lc += std::log(static_cast<double>(n - i) / static_cast<double>(i + 1));
  peak = lc;  // ln C(n, top)
  double sum = 0.0;
  lc = peak;
  for (long i = top; i <= n; ++i) {  // from the peak outward: top .. n
    const double e = lc - peak;
    if (e < -745) break;  // the rest is below the smallest double
    sum += std::exp(e);
    if (i < n) lc += std::log(static_cast<double>(n - i) / static_cast<double>(i + 1));
  }
  if (k < top) {  // k .. top - 1 (only when k < n/2): back from the peak
    lc = peak;
    for (long i = top; i > k; --i) {
      lc -= std::log(static_cast<double>(n - i + 1) / static_cast<double>(i));  // ln C(n, i - 1)
      const double e = lc - peak;
      if (e < -745) break;
      sum += std::exp(e);
    }
  }
  return std::min(1.0, std::exp(peak - ln2n) * sum);
}

Result<void, Failure> validate(const RobustOptions& o) {
  if (o.trials < 20 || o.trials > 100000)
    return bad("RobustOptions::trials", std::to_string(o.trials) + " in-sample plants must be in 20..10^5 (fewer cannot tell designs apart)");
  if (o.certify_trials < 1000 || o.certify_trials > kMaxTrials)
    return bad("RobustOptions::certify_trials", std::to_string(o.certify_trials) + " must be in 1000..10^6");
  if (!(o.budget > 0 && o.budget <= 86400)) return bad("RobustOptions::budget", shortest(o.budget) + " s must be in (0, 86400]");
  if (o.max_evaluations < 2 || o.max_evaluations > 1000000)
    return bad("RobustOptions::max_evaluations",
               std::to_string(o.max_evaluations) + " must be in 2..10^6 (the closed form and the search's start come first)");
  if (o.jobs < 1) return bad("RobustOptions::jobs", std::to_string(o.jobs) + " must be >= 1");
  if (o.plants.kind != PlantSpec::Kind::sampled && o.plants.kind != PlantSpec::Kind::box)
    return bad("RobustOptions::plants", "'" + o.plants.text + "' must be sampled or box:NAME=E,... (the design faces many plants)");
  if (o.plants.profile != PlantProfile::ideal)
    return bad("RobustOptions::plants", "'" + o.plants.text + "': give the plant profile in RobustOptions::profile (--plant-profile), not in the plants");
  if (o.plants.kind == PlantSpec::Kind::box && o.plants.groups == 0)
    return bad("RobustOptions::plants", "'" + o.plants.text + "' has no error above 0: the box is the nominal robot");
  if (o.plants.corners() > o.trials)
    return bad("RobustOptions::trials", std::to_string(o.trials) + " in-sample plants cannot hold the box's " +
                                            std::to_string(o.plants.corners()) + " corners");
  if (!(o.sigma_min > 0 && o.sigma_min < o.sigma_max && o.sigma_max < 1))
    return bad("RobustOptions::sigma_min", "t_s/t_f bounds [" + shortest(o.sigma_min) + ", " + shortest(o.sigma_max) +
                                               "] must satisfy 0 < min < max < 1");
  const bool tf_fixed = o.duration_min == 0 && o.duration_max == 0;
  if (!tf_fixed && !(o.duration_min > 0 && o.duration_min < o.duration_max && o.duration_max <= 3600))
    return bad("RobustOptions::duration_min", "t_f bounds [" + shortest(o.duration_min) + ", " + shortest(o.duration_max) +
                                                  "] s must satisfy 0 < min < max <= 3600");
  const bool c_default = o.cond_min == 0 && o.cond_max == 0;
  if (!c_default && !(ranges::cond_threshold.contains(o.cond_min) && o.cond_min < o.cond_max &&
                      ranges::cond_threshold.contains(o.cond_max)))
    return bad("RobustOptions::cond_min", "cond threshold bounds [" + shortest(o.cond_min) + ", " + shortest(o.cond_max) +
                                              "] must satisfy 1 < min < max <= 1e6");
  if (o.degree != 0 && (o.degree < 10 || o.degree > kMaxDegree))
    return bad("RobustOptions::degree", std::to_string(o.degree) + " must be 0 (default) or in 10.." + std::to_string(kMaxDegree));
  return Result<void, Failure>::success();
}

Result<RobustResult, Failure> design_robust(const Robot& robot, const PlanRequest& request,
                                            const PlanOptions& plan_options, const RobustOptions& o) {
  if (Result<void, Failure> v = validate(o); !v.ok()) return R::failure(v.error);
  const auto t_start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };

  RobustSummary sm;
  sm.plants = o.plants.text;
  sm.profile = to_string(o.profile);
  sm.trials = o.trials, sm.certify_trials = o.certify_trials, sm.corners = o.plants.corners();
  sm.budget = o.budget;
  sm.seed = o.seed;
  sm.certify_seed = o.certify_seed.value_or(Rng::stream(o.seed, 0x6365727469667931ull).next());
  if (!o.certify_seed && sm.certify_seed == o.seed) ++sm.certify_seed;
  if (sm.certify_seed == o.seed)
    return R::failure(Failure::bad_input, "RobustOptions::certify_seed",
                      "the certification seed equals the in-sample seed " + std::to_string(o.seed) + ": the sample would not be fresh");

  if (o.plants.kind == PlantSpec::Kind::sampled && o.profile == PlantProfile::ideal) {
    // sampled plants of a robot known exactly are all the nominal one (the realistic profile
    // still draws sensor noise per trial)
    const DynamicParams& u = robot.uncertainty;
    const Geometry& g = robot.precision;
    const FrictionParams& f = robot.friction_uncertainty;
    if (u.m3 == 0 && u.zz1 == 0 && u.zz2 == 0 && u.fs1 == 0 && u.fs2 == 0 && u.fv1 == 0 && u.fv2 == 0 && g.a == 0 &&
        g.l1 == 0 && g.l2 == 0 && g.l3 == 0 && g.l4 == 0 && f.fs_static1 == 0 && f.fs_static2 == 0 && f.stribeck_velocity == 0)
      return R::failure(Failure::bad_input, "RobustOptions::plants",
                        "'sampled': the robot file gives no uncertainty and no precision, so every sampled plant is the "
                        "nominal robot; give them, or a box of errors (box:m3=0.10,...)");
  }

  // The design space.
  Space sp;
  sp.sigma_lo = o.sigma_min, sp.sigma_hi = o.sigma_max;
  const double c0 = robot.control.cond_threshold;
  const double clo = o.cond_min > 0 ? o.cond_min : std::max(c0 / 3, 1.5), chi = o.cond_max > 0 ? o.cond_max : std::min(c0 * 3, 1e6);
  sp.logc_lo = std::log(clo), sp.logc_hi = std::log(chi);
  sp.tf = o.duration_max > 0;
  sp.tf_lo = o.duration_min, sp.tf_hi = o.duration_max;
  PlanRequest base = request;
  PlanOptions po = plan_options;
  if (o.singular_auto) {
    if (request.criterion != Criterion::wp_zero)
      return R::failure(Failure::bad_input, "RobustOptions::singular_auto",
                        "'auto' needs PlanRequest::criterion wp-zero (the reciprocal criterion depends on t_s at the point)");
    std::string why;
    if (!problems::locus_range(robot, request, sp.range, why))
      return R::failure(Failure::bad_input, "RobustOptions::singular_auto", "'auto': " + why);
    sp.locus = sp.range.q1_max > sp.range.q1_min;
    base.singular = sp.range.point;
    po.snap = false;
  }

  // The closed form: the user's request with the robot's threshold, as the planner gives it.
  const Result<Plan, PlanFailure> cf_plan = plan(robot, base, po);
  if (!cf_plan.ok()) {
    Error<Failure> e = rekind(cf_plan.error, Failure::bad_input);
    switch (cf_plan.error.kind) {  // the planner's refusal by name (README "Batch summary")
      case PlanFailure::unreachable: e.kind = Failure::unreachable; break;
      case PlanFailure::off_locus: e.kind = Failure::off_locus; break;
      case PlanFailure::same_assembly_mode: e.kind = Failure::same_assembly_mode; break;
      case PlanFailure::ill_posed: e.kind = Failure::ill_posed; break;
      case PlanFailure::validation_failed: e.kind = Failure::validation_failed; break;
      default: break;
    }
    return R::failure(std::move(e));
  }
  const int dmin = cf_plan.value.request.degree;  // the planner's default (or the user's) degree
  const int degree = o.degree != 0 ? o.degree : std::min(std::max(dmin, 10) + 2, kMaxDegree);
  sm.closed_form = RobustDesign{base.t_cross, base.duration, cf_plan.value.request.singular, c0, dmin, {}};

  // The free coefficients at the search's degree, from its own closed form.
  PlanRequest at_degree = base;
  at_degree.degree = degree;
  if (o.free_coefficients) {
    const Result<Plan, PlanFailure> pd = plan(robot, at_degree, po);
    if (!pd.ok())
      return R::failure(Failure::bad_input, "RobustOptions::degree",
                        "the closed form at degree " + std::to_string(degree) + ", the search's start, is refused: " + pd.error.message);
    const problems::FreeCoefficients fc = problems::free_coefficients(robot, pd.value);
    sp.nz = fc.count;
    sp.zr = 0.3 * std::sqrt(fc.energy);  // a move of the order of a third of the path's own
  }
  sm.variables = sp.dims();

  auto design_of = [&](const double* u) {
    RobustDesign d;
    const double sigma = sp.sigma_lo + u[0] * (sp.sigma_hi - sp.sigma_lo);
    d.cond_threshold = std::exp(sp.logc_lo + u[1] * (sp.logc_hi - sp.logc_lo));
    int i = 2;
    d.duration = sp.tf ? sp.tf_lo + u[i++] * (sp.tf_hi - sp.tf_lo) : base.duration;
    d.t_cross = sigma * d.duration;
    d.singular = base.singular;
    if (sp.locus) {
      const double q1 = sp.range.q1_min + u[i++] * (sp.range.q1_max - sp.range.q1_min);
      if (!problems::locus_point_at(robot, sp.range, q1, d.singular)) d.singular = Vec2::Constant(NAN);
    }
    d.degree = degree;
    for (int k = 0; k < sp.nz; ++k) d.z.push_back((2 * u[i + k] - 1) * sp.zr);
    return d;
  };
  auto robot_for = [&](double threshold) {
    Robot r = robot;
    r.control.cond_threshold = threshold;
    return r;
  };
  // A candidate's feedforward must stay within the robot's torque limit, or within the closed
  // form's own peak where that is higher (the planner's torque accounting, on its grid).
  PathCheckOptions torque_check;
  torque_check.grid_rate = po.grid_rate;
  torque_check.torques = true;
  {
    const Result<PathCheck, PlanFailure> c = check_path(robot, cf_plan.value.trajectory, torque_check);
    torque_check.torque_limit = std::max(robot.control.torque_limit, c.value.peak_tau.maxCoeff());
  }
  auto plan_of = [&](const RobustDesign& d) {
    PlanRequest rq = base;
    rq.t_cross = d.t_cross, rq.duration = d.duration, rq.singular = d.singular, rq.degree = d.degree;
    const Robot rc = robot_for(d.cond_threshold);
    Result<Plan, PlanFailure> p = d.z.empty() && d.degree == dmin ? plan(rc, rq, po)
                                                                  : problems::plan_with_free_coefficients(rc, rq, po, d.z);
    if (p.ok())
      if (Result<PathCheck, PlanFailure> c = check_path(rc, p.value.trajectory, torque_check); !c.ok()) {
        Result<Plan, PlanFailure> r = Result<Plan, PlanFailure>::failure(std::move(c.error));
        r.value = std::move(p.value);
        return r;
      }
    return p;
  };
  // Replays a design on `n` plants of `seed`; the run_trials error when it cannot.
  auto replay = [&](const RobustDesign& d, const Plan& p, long n, std::uint64_t seed, bool score, DesignRates& out,
                    Outcomes* each) {
    const Robot rc = robot_for(d.cond_threshold);
    const SimOptions so = with_profile(sim_options(rc), o.profile);
    Result<TrialsSummary, SimError> t =
        run_trials(rc, o.plants, ReferenceTrajectory::from_trajectory(p.trajectory), so, n, seed, o.jobs);
    if (!t.ok()) return Result<void, SimError>::failure(std::move(t.error));
    out = rates_of(t.value, so.tolerance, score);
    if (each) *each = outcomes_of(t.value);
    return Result<void, SimError>::success();
  };
  auto replay_failed = [&](const char* field, const char* what, const Error<SimError>& e) {
    return R::failure(Failure::bad_input, field, std::string(what) + " cannot be replayed: " + e.message);
  };

  // In-sample closed form. Its replay time sets the certification's share of the budget (two
  // designs on certify_trials plants, with a 25 % margin); the search gets the rest.
  const double t_before = elapsed();
  if (Result<void, SimError> v = replay(sm.closed_form, cf_plan.value, o.trials, o.seed, true, sm.in_sample_closed_form, nullptr);
      !v.ok())
    return replay_failed("RobustOptions::plants", "the closed form", v.error);
  ++sm.evaluations;
  const double per_trial = (elapsed() - t_before) / static_cast<double>(o.trials);
  // The search keeps at least 20 % of the budget: on a machine too slow for the certification
  // to fit, the design takes longer than the budget (the summary's times say by how much).
  const double certify_estimate = 2.5 * per_trial * static_cast<double>(o.certify_trials);
  const double search_budget = std::max(0.2 * o.budget, o.budget - certify_estimate);
  RobustProgress prog;
  prog.closed_form = prog.best = sm.in_sample_closed_form.score;
  ProgressClock clock;
  auto report_progress = [&](bool force) {
    if (!o.progress) return;
    double now = 0;
    if (clock.due(o.progress.period, now) || force) prog.seconds = now > 0 ? now : clock.seconds(), o.progress.call(prog);
  };

  // The search's objective: minus the in-sample score. Kept: the best score (progress, report) and
  // the candidate, the best design by (crossed ∧ safe, validated, score) among those that dominate
  // the closed form in-sample.
  std::string first_refusal;  // why the first refused candidate was refused
  double best_score = -1e300;
  DesignRates best_rates;
  std::vector<double> start_u, cand_u;
  double start_score = -1e300;
  DesignRates cand_rates;
  auto objective = [&](const double* u) {
    const RobustDesign d = design_of(u);
    ++sm.evaluations, ++prog.evaluations;
    double score = kInfeasible;
    DesignRates r;
    const Result<Plan, PlanFailure> p = plan_of(d);
    Result<void, SimError> v = Result<void, SimError>::success();
    if (p.ok()) v = replay(d, p.value, o.trials, o.seed, true, r, nullptr);
    if (p.ok() && v.ok()) {
      score = r.score;
      if (score > best_score) best_score = score, best_rates = r;
      if (score > start_score) start_score = score, start_u.assign(u, u + sp.dims());
      if (dominates(r, sm.in_sample_closed_form) &&
          (cand_u.empty() || std::make_tuple(r.crossed_safe, r.validated, r.score) >
                                 std::make_tuple(cand_rates.crossed_safe, cand_rates.validated, cand_rates.score)))
        cand_rates = r, cand_u.assign(u, u + sp.dims());
    } else {
      ++sm.infeasible;
      if (first_refusal.empty()) first_refusal = !p.ok() ? p.error.message : "the replay refused it: " + v.error.message;
      if (start_u.empty()) start_u.assign(u, u + sp.dims());
    }
    prog.best = std::max(prog.best, score);
    report_progress(false);
    return -score;
  };
  const int n = sp.dims();
  auto over = [&] { return elapsed() >= search_budget || sm.evaluations >= o.max_evaluations; };

  // Stage 1: the search's own closed form (the request's t_s / t_f, threshold, t_f and point, z = 0),
  // then a Halton scan of 4k + 4 points of the k variables other than z, z = 0 (a fixed count).
  std::vector<double> u0(static_cast<size_t>(n), 0.5);
  auto unit = [](double v, double lo, double hi) { return std::clamp((v - lo) / (hi - lo), 0.0, 1.0); };
  u0[0] = unit(base.t_cross / base.duration, sp.sigma_lo, sp.sigma_hi);
  u0[1] = unit(std::log(c0), sp.logc_lo, sp.logc_hi);
  {
    int i = 2;
    if (sp.tf) u0[static_cast<size_t>(i++)] = unit(base.duration, sp.tf_lo, sp.tf_hi);
    if (sp.locus) u0[static_cast<size_t>(i++)] = unit(sp.range.q1, sp.range.q1_min, sp.range.q1_max);
  }
  prog.stage = 1;
  objective(u0.data());
  static const int primes[4] = {2, 3, 5, 7};
  const int scan = 4 * sp.scan_dims() + 4;
  for (int k = 1; k <= scan && !over(); ++k) {
    std::vector<double> u = u0;
    for (int j = 0; j < sp.scan_dims(); ++j) u[static_cast<size_t>(j)] = halton(k, primes[j]);
    objective(u.data());
  }
  // Stage 2: BOBYQA over every variable from the best-scoring point so far.
  sm.stop = elapsed() >= search_budget ? "budget" : "evaluations";
  if (!over()) {
    prog.stage = 2;
    problems::BoxMinimizeOptions bo;
    bo.max_seconds = std::max(0.05, search_budget - elapsed());
    bo.max_evaluations = std::max(1, o.max_evaluations - sm.evaluations);
    bo.initial_step = 0.1;
    bo.x_tolerance = 1e-3;
    const problems::BoxMinimizeResult br = problems::minimize_in_box(
        objective, start_u, std::vector<double>(static_cast<size_t>(n), 0.0), std::vector<double>(static_cast<size_t>(n), 1.0), bo);
    sm.converged = br.converged;
    sm.stop = br.status == "XTOL_REACHED" || br.status == "SUCCESS" ? "converged"
              : br.status == "FTOL_REACHED"                          ? "plateau"
              : br.unavailable                                       ? br.message
              : br.status == "MAXTIME_REACHED"                       ? "budget"
              : br.status == "MAXEVAL_REACHED"                       ? "evaluations"
                                                                     : br.status;
  }
  sm.seconds = elapsed();
  report_progress(true);
  // Every candidate but the closed form refused, over at least the scan: the bounds admit no design.
  if (sm.infeasible == sm.evaluations - 1 && sm.infeasible >= scan + 1) {
    std::string bounds = "t_s/t_f " + shortest(sp.sigma_lo) + ".." + shortest(sp.sigma_hi) + ", cond threshold " +
                         shortest(clo) + ".." + shortest(chi);
    if (sp.tf) bounds += ", t_f " + shortest(sp.tf_lo) + ".." + shortest(sp.tf_hi) + " s";
    if (sp.locus) bounds += ", the locus q1 " + shortest(sp.range.q1_min) + ".." + shortest(sp.range.q1_max) + " rad";
    return R::failure(Failure::bad_input, "Job::robust",
                      "no design within the searched bounds (" + bounds + ") passes the planner's checks: all " +
                          std::to_string(sm.infeasible) + " candidates refused, the first: " + first_refusal);
  }
  sm.in_sample_best = best_score > kInfeasible ? best_rates : sm.in_sample_closed_form;
  const bool gain = !cand_u.empty();
  if (gain) sm.candidate = design_of(cand_u.data()), sm.in_sample_candidate = cand_rates;

  // Certification on the fresh sample: the same plants (and sensor noise) for both designs.
  const auto t_cert = std::chrono::steady_clock::now();
  RobustResult out;
  out.plan = cf_plan.value;
  out.cond_threshold = c0;
  sm.chosen = sm.closed_form;
  Outcomes cf_each, cand_each;
  if (Result<void, SimError> v = replay(sm.closed_form, cf_plan.value, o.certify_trials, sm.certify_seed, false,
                                        sm.certified_closed_form, &cf_each);
      !v.ok())
    return replay_failed("RobustOptions::certify_trials", "the closed form", v.error);
  char buf[500];
  if (!gain) {
    std::snprintf(buf, sizeof buf,
                  "no improvement found: no design crossed (and stayed safe) or validated more of the %ld in-sample plants "
                  "than the closed form (%ld, %ld) without doing worse on the other%s; writing the closed form",
                  o.trials, sm.in_sample_closed_form.crossed_safe, sm.in_sample_closed_form.validated,
                  sm.infeasible == sm.evaluations - 1 ? " (the search was cut short and every candidate it ran was refused)" : "");
  } else {
    const Result<Plan, PlanFailure> bp = plan_of(sm.candidate);
    if (!bp.ok()) return R::failure(Failure::internal_error, "", "the candidate no longer plans: " + bp.error.message);
    sm.candidate.singular = bp.value.request.singular;  // as planned (snapped with --snap)
    if (Result<void, SimError> v = replay(sm.candidate, bp.value, o.certify_trials, sm.certify_seed, false,
                                          sm.certified_candidate, &cand_each);
        !v.ok())
      return replay_failed("RobustOptions::certify_trials", "the candidate", v.error);
    sm.certified = true;
    // The paired comparison, one sign test on each plant's level: 0 not crossed or unsafe, 1
    // crossed and safe, 2 validated (validated implies crossed and safe).
    const DesignRates &a = sm.certified_closed_form, &b = sm.certified_candidate;
    for (size_t i = 0; i < cf_each.validated.size(); ++i) {
      const int la = cf_each.crossed_safe[i] + cf_each.validated[i], lb = cand_each.crossed_safe[i] + cand_each.validated[i];
      sm.gained += lb > la, sm.lost += la > lb;
    }
    sm.p_value = sign_test(sm.gained, sm.gained + sm.lost);
    sm.improved = dominates(b, a) && sm.p_value < 0.05;
    std::snprintf(buf, sizeof buf,
                  "%s %ld fresh plants: crossed and safe %ld -> %ld, validated %ld -> %ld (%ld plants better, %ld worse, "
                  "sign test p = %.2g)%s",
                  sm.improved ? "certified on" : "the in-sample gain did not hold on", o.certify_trials, a.crossed_safe,
                  b.crossed_safe, a.validated, b.validated, sm.gained, sm.lost, sm.p_value,
                  sm.improved ? "" : "; writing the closed form");
    if (sm.improved) {
      out.plan = bp.value;
      out.cond_threshold = sm.candidate.cond_threshold;
      sm.chosen = sm.candidate;
    }
  }
  sm.message = buf;
  sm.certify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cert).count();
  out.summary = std::move(sm);
  return R::success(std::move(out));
}

namespace {
std::string rate_line(const DesignRates& d) {
  char b[300];
  const Interval c = wilson_interval(d.crossed_safe, d.trials);
  std::snprintf(b, sizeof b, "crossed and safe %ld/%ld [%.1f, %.1f] %%, validated %ld/%ld [%.1f, %.1f] %%", d.crossed_safe,
                d.trials, 100 * c.lo, 100 * c.hi, d.validated, d.trials, 100 * d.validated_ci.lo, 100 * d.validated_ci.hi);
  return b;
}
std::string design_line(const RobustDesign& d) {
  char b[300];
  const long moved = std::count_if(d.z.begin(), d.z.end(), [](double z) { return z != 0.0; });
  std::snprintf(b, sizeof b, "t_s %.4f s of t_f %.4f s, cond threshold %.3g, degree %d, %ld of %zu free coefficients moved",
                d.t_cross, d.duration, d.cond_threshold, d.degree, moved, d.z.size());
  return b;
}
}  // namespace

std::string RobustSummary::brief() const {
  return std::string(improved ? "robust design" : "closed form kept") + ": " + message;
}

std::string RobustSummary::full_report() const {
  char b[600];
  std::string s;
  std::snprintf(b, sizeof b, "  search         %d variables, %d candidates (%d refused) in %.1f s, %s\n", variables, evaluations,
                infeasible, seconds, converged ? ("converged (" + stop + ")").c_str() : ("stopped: " + stop).c_str());
  s += b;
  std::snprintf(b, sizeof b, "  in-sample      %ld plants (%s, %s, seed %llu): closed form score %.4f, best %.4f (not the result)\n",
                trials, plants.c_str(), profile.c_str(), static_cast<unsigned long long>(seed), in_sample_closed_form.score,
                in_sample_best.score);
  s += b;
  std::snprintf(b, sizeof b, "  certified on   %ld fresh plants (seed %llu%s)\n", certify_trials,
                static_cast<unsigned long long>(certify_seed), corners > 0 ? (", " + std::to_string(corners) + " box corners").c_str() : "");
  s += b;
  s += "    closed form  " + rate_line(certified_closed_form) + "\n";
  if (certified) s += "    candidate    " + rate_line(certified_candidate) + "\n";
  if (certified) s += "  candidate      " + design_line(candidate) + (improved ? "\n" : " (not written)\n");
  s += "  written        " + std::string(improved ? "the candidate" : "the closed form") + "\n";
  if (seconds + certify_seconds > budget) {
    std::snprintf(b, sizeof b, "  budget         %.1f s of search and %.1f s of certification exceed the %.3g s budget (a slow machine: "
                  "raise --budget or lower --certify-trials)\n", seconds, certify_seconds, budget);
    s += b;
  }
  s += "  result         " + message + "\n";
  return s;
}

namespace {
void emit_rates(io::YamlOut& y, const char* key, const DesignRates& d) {
  y.key(key).begin_map();
  y.key("trials").value(d.trials);
  for (int p = 0; p < kVerdictParts; ++p) {
    y.key(to_string(static_cast<VerdictPart>(p))).begin_map(io::YamlOut::Style::flow);
    y.key("passed").value(d.passed[static_cast<size_t>(p)]).num("lo", d.ci[static_cast<size_t>(p)].lo).num("hi", d.ci[static_cast<size_t>(p)].hi);
    y.end_map();
  }
  y.key("validated").begin_map(io::YamlOut::Style::flow);
  y.key("passed").value(d.validated).num("lo", d.validated_ci.lo).num("hi", d.validated_ci.hi);
  y.end_map();
  const Interval cs = wilson_interval(d.crossed_safe, d.trials);
  y.key("crossed_and_safe").begin_map(io::YamlOut::Style::flow);
  y.key("passed").value(d.crossed_safe).num("lo", cs.lo).num("hi", cs.hi);
  y.end_map();
  y.num("peak_torque", d.peak_torque);
  y.end_map();
}
void emit_design(io::YamlOut& y, const char* key, const RobustDesign& d) {
  y.key(key).begin_map();
  y.num("t_cross", d.t_cross).num("duration", d.duration).vec("singular", d.singular).num("cond_threshold", d.cond_threshold);
  y.key("degree").value(d.degree);
  y.key("free_coefficients").begin_seq(io::YamlOut::Style::flow);
  for (double z : d.z) y.number(z);
  y.end_seq();
  y.end_map();
}
}  // namespace

void emit_robustness(io::YamlOut& y, const RobustSummary& s) {
  y.key("robustness").begin_map();
  y.key("plants").value(s.plants).key("profile").value(s.profile);
  y.key("result").value(s.improved ? "robust" : "closed_form").key("message").value(s.message);
  y.key("search").begin_map();
  y.key("trials").value(s.trials).key("seed").value(static_cast<unsigned long long>(s.seed));
  y.key("variables").value(s.variables).key("evaluations").value(s.evaluations).key("refused").value(s.infeasible);
  y.key("converged").value(s.converged).key("stop").value(s.stop);
  y.key("in_sample_score").begin_map(io::YamlOut::Style::flow).num("closed_form", s.in_sample_closed_form.score).num("best", s.in_sample_best.score).end_map();
  if (s.certified) {  // the candidate's in-sample counts, against the closed form's (never the result)
    y.key("in_sample_counts").begin_map(io::YamlOut::Style::flow);
    y.key("closed_form_crossed_and_safe").value(s.in_sample_closed_form.crossed_safe);
    y.key("closed_form_validated").value(s.in_sample_closed_form.validated);
    y.key("candidate_crossed_and_safe").value(s.in_sample_candidate.crossed_safe);
    y.key("candidate_validated").value(s.in_sample_candidate.validated);
    y.end_map();
  }
  y.end_map();
  emit_design(y, "closed_form", s.closed_form);
  if (s.certified) emit_design(y, "candidate", s.candidate);  // the search's, written or not (result says)
  y.key("certification").begin_map();
  y.key("trials").value(s.certify_trials).key("seed").value(static_cast<unsigned long long>(s.certify_seed));
  y.key("box_corners").value(s.corners);
  emit_rates(y, "closed_form", s.certified_closed_form);
  if (s.certified) {
    emit_rates(y, "candidate", s.certified_candidate);
    y.key("paired").begin_map(io::YamlOut::Style::flow);
    y.key("gained").value(s.gained).key("lost").value(s.lost).num("p_value", s.p_value);
    y.end_map();
  }
  y.end_map();
  y.end_map();
}

}  // namespace fivebar::pipeline
